#include "plat/gpio.hpp"

#include <gpiod.h>

#include <cerrno>

namespace plat {

using fsw::dev::DevStatus;

LibgpiodLine::~LibgpiodLine() { close(); }

void LibgpiodLine::close() {
  if (line_ != nullptr) {
    gpiod_line_release(line_);
    line_ = nullptr;
  }
  if (chip_ != nullptr) {
    gpiod_chip_close(chip_);
    chip_ = nullptr;
  }
}

DevStatus LibgpiodLine::open(const GpioLineConfig& cfg) {
  close();
  if (cfg.chip == nullptr) return DevStatus::kNotOpen;
  chip_ = gpiod_chip_open_lookup(cfg.chip);
  if (chip_ == nullptr) {
    last_errno_ = errno;
    return DevStatus::kNotOpen;
  }
  gpiod_line* line = gpiod_chip_get_line(chip_, cfg.offset);
  if (line == nullptr) {
    last_errno_ = errno;
    close();
    return DevStatus::kNotOpen;
  }
  const int flags = cfg.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  const int rc = cfg.output
                     ? gpiod_line_request_output_flags(line, cfg.consumer, flags, cfg.initial_asserted ? 1 : 0)
                     : gpiod_line_request_input_flags(line, cfg.consumer, flags);
  if (rc != 0) {
    last_errno_ = errno;  // EBUSY: another process holds the line
    close();
    return DevStatus::kNotOpen;
  }
  line_ = line;
  return DevStatus::kOk;
}

DevStatus LibgpiodLine::set(bool asserted) {
  if (line_ == nullptr) return DevStatus::kNotOpen;
  if (gpiod_line_set_value(line_, asserted ? 1 : 0) != 0) {
    last_errno_ = errno;
    return DevStatus::kError;
  }
  return DevStatus::kOk;
}

DevStatus LibgpiodLine::get(bool& asserted) {
  if (line_ == nullptr) return DevStatus::kNotOpen;
  const int v = gpiod_line_get_value(line_);
  if (v < 0) {
    last_errno_ = errno;
    return DevStatus::kError;
  }
  asserted = v != 0;
  return DevStatus::kOk;
}

DevStatus SimGpioLine::set(bool asserted) {
  if (!open_) return DevStatus::kNotOpen;
  if (fail_writes_) return DevStatus::kError;
  value_ = asserted;
  ++writes_;
  return DevStatus::kOk;
}

DevStatus SimGpioLine::get(bool& asserted) {
  if (!open_) return DevStatus::kNotOpen;
  asserted = value_;
  return DevStatus::kOk;
}

}  // namespace plat
