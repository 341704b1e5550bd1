// GPIO lines for the motor kill line, the arm switch and the status LED.
//
// GpioLine is the seam: LibgpiodLine drives a real line through the libgpiod 1.6 C API on the
// board; SimGpioLine is the simulated line for SIL and the bench, and the fake for tests
// (with injectable open/write failures). Values are logical: true = asserted, with the
// wiring's polarity handled by active_low at open.
#pragma once

#include <cstdint>

#include "fsw/devices.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace plat {

class GpioLine {
 public:
  virtual ~GpioLine() = default;
  virtual bool is_open() const = 0;
  virtual fsw::dev::DevStatus set(bool asserted) = 0;
  virtual fsw::dev::DevStatus get(bool& asserted) = 0;
};

struct GpioLineConfig {
  const char* chip = "gpiochip0";  // name, path or number, as gpiod_chip_open_lookup takes
  unsigned offset = 0;
  bool output = true;
  bool active_low = false;
  bool initial_asserted = false;  // output only: level requested atomically with the line
  const char* consumer = "quadfsw";
};

class LibgpiodLine final : public GpioLine {
 public:
  LibgpiodLine() = default;
  ~LibgpiodLine() override;
  LibgpiodLine(const LibgpiodLine&) = delete;
  LibgpiodLine& operator=(const LibgpiodLine&) = delete;

  // kNotOpen when the chip or line does not exist or is held by another process.
  fsw::dev::DevStatus open(const GpioLineConfig& cfg);
  void close();
  bool is_open() const override { return line_ != nullptr; }
  fsw::dev::DevStatus set(bool asserted) override;
  fsw::dev::DevStatus get(bool& asserted) override;
  int last_errno() const { return last_errno_; }

 private:
  gpiod_chip* chip_ = nullptr;
  gpiod_line* line_ = nullptr;
  int last_errno_ = 0;
};

class SimGpioLine final : public GpioLine {
 public:
  explicit SimGpioLine(bool open = true, bool initial = false) : open_(open), value_(initial) {}
  bool is_open() const override { return open_; }
  fsw::dev::DevStatus set(bool asserted) override;
  fsw::dev::DevStatus get(bool& asserted) override;

  // Test and bench hooks.
  void set_open(bool open) { open_ = open; }
  void fail_writes(bool fail) { fail_writes_ = fail; }
  void drive_input(bool asserted) { value_ = asserted; }  // e.g. the pilot flips the arm switch
  bool value() const { return value_; }
  std::uint32_t writes() const { return writes_; }

 private:
  bool open_;
  bool value_;
  bool fail_writes_ = false;
  std::uint32_t writes_ = 0;
};

}  // namespace plat
