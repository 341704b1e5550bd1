// libFuzzer: arbitrary bytes published on the bus and dispatched as commands to an app.
// Checks the length-first dispatch: no out-of-bounds read whatever the header claims.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fsw/app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"

namespace {
class FuzzApp final : public fsw::App {
 public:
  FuzzApp() : fsw::App("fuzz") {}
  fsw::Status init(fsw::AppContext&) override {
    set_command_mid(fsw::make_cmd_mid(0x7F));
    return fsw::Status::kOk;
  }
  void cycle(std::uint64_t) override {}

 protected:
  std::size_t command_length(std::uint8_t fc) const override { return fc == 2 ? 16 : 0; }
  bool handle_command(std::uint8_t, const void* p, std::size_t len) override {
    std::uint8_t copy[16];
    std::memcpy(copy, p, len);  // len is guaranteed 16 here
    return copy[15] != 0xEE;
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fsw::SoftwareBus sb;
  static fsw::LockstepClock clock;
  static fsw::EventService ev(&sb, &clock, [] {
    fsw::EventConfig c;
    c.console = false;
    return c;
  }());
  static FuzzApp app;
  static fsw::AppContext ctx;
  static bool once = false;
  if (!once) {
    ctx.sb = &sb;
    ctx.events = &ev;
    ctx.clock = &clock;
    app.attach(ctx);
    app.init(ctx);
    once = true;
  }
  // Exact-size heap copy so ASan catches any read past the input.
  std::vector<std::uint8_t> buf(data, data + size);
  (void)app.dispatch_command(buf.data(), buf.size());
  (void)sb.publish(buf.data(), buf.size());
  return 0;
}
