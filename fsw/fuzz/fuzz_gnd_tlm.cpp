// libFuzzer: the ground tool's telemetry decoder and recording reader. Input byte 0 picks the
// path: even, a telemetry packet decoded against every telemetry description of ci and to
// (fields, arrays, text; the dictionary's sizes and offsets against a packet of any length);
// odd, the rest is read as a recording, record by record (the reader's memory stream, the same
// fread parsing as on a file), each record decoded as gnd replay --print does.
#include <string>
#include <vector>

#include "ci_app.hpp"
#include "gnd_codec.hpp"
#include "gnd_record.hpp"
#include "to_app.hpp"

namespace {
struct Rig {
  fsw::MessageDictionary dict;
  Rig() {
    ci::CiApp ci_app;
    to::ToApp to_app;
    ci_app.register_messages(dict);
    to_app.register_messages(dict);
  }
};

void decode_any(const fsw::MessageDictionary& dict, const std::uint8_t* p, std::size_t len) {
  if (len < fsw::kPrimaryHeaderSize) return;
  const fsw::MessageDesc* d = gnd::find_telemetry(dict, fsw::get_msg_id(p));
  if (d == nullptr) return;
  (void)gnd::decode_fields(*d, p, len);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Rig rig;
  if (size < 1) return 0;
  const std::vector<std::uint8_t> body(data + 1, data + size);  // exact-size copy
  if ((data[0] & 1u) == 0) {
    // Every telemetry description, so a packet of one id is also tried against the others.
    for (std::size_t i = 0; i < rig.dict.size(); ++i) {
      const fsw::MessageDesc& d = rig.dict.at(i);
      if (d.kind == fsw::MsgKind::kTelemetry) (void)gnd::decode_fields(d, body.data(), body.size());
    }
    decode_any(rig.dict, body.data(), body.size());
    return 0;
  }
  gnd::RecordReader r;
  std::string error;
  if (!r.open_memory(body.data(), body.size(), &error)) {
    if (error.empty()) __builtin_trap();  // a refusal must say why
    return 0;
  }
  gnd::Record rec;
  bool truncated = false;
  for (int i = 0; i < 4096 && r.next(rec, &truncated); ++i) decode_any(rig.dict, rec.bytes.data(), rec.bytes.size());
  return 0;
}
