#include "fsw/app.hpp"

#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace fsw {

void add_common_commands(MessageDictionary& dict, const char* app_name, MsgId cmd_mid, const char* reset_description) {
  static const char* const kSuffix[] = {".NOOP", ".RESET_COUNTERS"};
  for (std::uint8_t fc = kFcNoop; fc <= kFcResetCounters; ++fc) {
    char name[kAppNameMax + 24];
    std::size_t n = 0;
    for (const char* p = app_name; *p != '\0' && n < kAppNameMax; ++p) {
      name[n++] = static_cast<char>(std::toupper(static_cast<unsigned char>(*p)));
    }
    std::snprintf(name + n, sizeof name - n, "%s", kSuffix[fc]);
    // A full name store leaves the name null: the dictionary refuses and counts it.
    (void)add_cmd<CommonCmd>(dict, dict.store_name(name), cmd_mid, fc,
                             fc == kFcNoop ? "No-op: counts and raises an INFO event" : reset_description);
  }
}

App::App(const char* name) {
  std::snprintf(name_, sizeof name_, "%s", name ? name : "?");
  std::memset(cmd_buf_, 0, sizeof cmd_buf_);
}

bool App::event(std::uint16_t id, EventType t, const char* fmt, ...) {
  if (ctx_ == nullptr || ctx_->events == nullptr) return false;
  va_list ap;
  va_start(ap, fmt);
  bool ok = false;
  if (dispatching_valid_ && t >= EventType::kError) {
    char text[kEventTextMax + 1];
    const std::size_t n = format_command_ref(dispatching_, text, sizeof text);
    (void)std::vsnprintf(text + n, sizeof text - n, fmt, ap);  // truncation keeps the tag
    ok = ctx_->events->send(name_, id, t, "%s", text);
  } else {
    ok = ctx_->events->vsend(name_, id, t, fmt, ap);
  }
  va_end(ap);
  return ok;
}

bool App::dispatch_command(const void* packet, std::size_t len) {
  dispatching_valid_ = command_ref_of(packet, len, dispatching_);
  const bool ok = dispatch_checked(packet, len);
  dispatching_valid_ = false;
  return ok;
}

bool App::dispatch_checked(const void* packet, std::size_t len) {
  // Length first: nothing else in the packet may be read before we know it is all there.
  if (packet == nullptr || len < kCmdHeaderSize) {
    ++cmd_err_count_;
    event(kEvtCmdTruncated, EventType::kError, "command rejected: %zu bytes, header needs %zu", len, kCmdHeaderSize);
    return false;
  }
  const std::size_t hdr_len = get_total_length(packet);
  if (hdr_len != len) {
    ++cmd_err_count_;
    event(kEvtCmdBadLength, EventType::kError, "command rejected: header length %zu != received %zu", hdr_len, len);
    return false;
  }
  const MsgId mid = get_msg_id(packet);
  if (cmd_mid_ == 0 || mid != cmd_mid_) {
    ++cmd_err_count_;
    event(kEvtCmdBadMid, EventType::kError, "command rejected: mid 0x%04X is not 0x%04X", mid, cmd_mid_);
    return false;
  }
  if (!checksum_valid(packet, len)) {
    ++cmd_err_count_;
    event(kEvtCmdBadChecksum, EventType::kError, "command rejected: bad checksum (mid 0x%04X fc %u)", mid,
          get_function_code(packet));
    return false;
  }
  const std::uint8_t fc = get_function_code(packet);
  if (fc == kFcNoop || fc == kFcResetCounters) {
    if (len != kCmdHeaderSize) {
      ++cmd_err_count_;
      event(kEvtCmdBadLength, EventType::kError, "command rejected: fc %u length %zu, expected %zu", fc, len,
            kCmdHeaderSize);
      return false;
    }
    if (fc == kFcNoop) {
      ++cmd_count_;
      event(kEvtNoop, EventType::kInfo, "no-op command received");
    } else {
      cmd_count_ = 0;
      cmd_err_count_ = 0;
      on_reset_counters();
      event(kEvtResetCounters, EventType::kInfo, "counters reset");
    }
    return true;
  }
  const std::size_t expected = command_length(fc);
  if (expected == 0) {
    ++cmd_err_count_;
    event(kEvtCmdBadFc, EventType::kError, "command rejected: unknown function code %u", fc);
    return false;
  }
  if (expected != len) {
    ++cmd_err_count_;
    event(kEvtCmdBadLength, EventType::kError, "command rejected: fc %u length %zu, expected %zu", fc, len, expected);
    return false;
  }
  if (!handle_command(fc, packet, len)) {
    ++cmd_err_count_;
    return false;
  }
  ++cmd_count_;
  return true;
}

std::size_t App::process_commands(PipeId pipe, std::size_t max) {
  if (ctx_ == nullptr || ctx_->sb == nullptr) return 0;
  std::size_t n = 0;
  for (; n < max; ++n) {
    std::size_t len = 0;
    const SbStatus st = ctx_->sb->receive(pipe, cmd_buf_, sizeof cmd_buf_, len, 0);
    if (st == SbStatus::kNoMessage) break;
    if (st != SbStatus::kOk) {
      ++cmd_err_count_;
      event(kEvtCmdTruncated, EventType::kError, "command receive failed: %s", to_string(st));
      continue;
    }
    // dispatch_command() rejects (and counts) anything that is not a valid command for us.
    dispatch_command(cmd_buf_, len);
  }
  return n;
}

void App::fill_hk_common(AppHkCommon& hk, std::uint32_t table_crc) const {
  hk.cmd_count = cmd_count_;
  hk.cmd_error_count = cmd_err_count_;
  hk.table_crc = table_crc;
}

bool App::table_path(const char* file, char* out, std::size_t cap) const {
  const char* dir = (ctx_ && ctx_->tables_dir) ? ctx_->tables_dir : "tables";
  const int n = std::snprintf(out, cap, "%s/%s", dir, file ? file : "");
  return n > 0 && static_cast<std::size_t>(n) < cap;
}

}  // namespace fsw

namespace fsw::dev {
const char* to_string(DevStatus s) {
  switch (s) {
    case DevStatus::kOk: return "ok";
    case DevStatus::kNoData: return "no data";
    case DevStatus::kStale: return "stale";
    case DevStatus::kError: return "error";
    case DevStatus::kNotOpen: return "not open";
  }
  return "?";
}
}  // namespace fsw::dev
