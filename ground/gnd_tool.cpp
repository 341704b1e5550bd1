#include "gnd_tool.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <map>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fsw/command_ref.hpp>
#include <fsw/event.hpp>
#include <fsw/executive.hpp>
#include <plat/udp_socket.hpp>

#include "ci_auth.hpp"
#include "ci_validator.hpp"
#include "gnd_codec.hpp"
#include "gnd_record.hpp"
#include "gnd_segment.hpp"
#include "to_image.hpp"
#include "msg/to_msgs.hpp"

namespace gnd {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string key_path(const LinkOptions& o) {
  return o.key_file.empty() ? ci::default_key_path() : ci::expand_home(o.key_file);
}

std::string counter_path(const LinkOptions& o) {
  return o.counter_file.empty() ? ci::default_ground_counter_path() : ci::expand_home(o.counter_file);
}

}  // namespace

bool open_listener(const LinkOptions& o, plat::UdpSocket& s, std::string& error) {
  plat::Endpoint ep;
  if (!plat::Endpoint::parse("127.0.0.1", o.tlm_port, ep)) return false;
  const char* env = std::getenv("GND_LISTEN_ADDRESS");
  if (env != nullptr && !plat::Endpoint::parse(env, o.tlm_port, ep)) {
    error = std::string("GND_LISTEN_ADDRESS '") + env + "' is not an IPv4 address";
    return false;
  }
  // No SO_REUSEADDR: a second listener on the same port would silently steal packets.
  if (s.open(ep, false) != plat::NetStatus::kOk) {
    error = "cannot listen for telemetry on UDP port " + std::to_string(o.tlm_port) + " (" +
            std::strerror(s.last_errno()) + "; is another gnd running?)";
    return false;
  }
  return true;
}

namespace {

// Receives one datagram, waiting at most timeout_s. False on timeout.
bool receive(plat::UdpSocket& s, std::vector<std::uint8_t>& buf, std::size_t& len, double timeout_s) {
  if (!s.wait_readable(static_cast<std::uint32_t>(std::max(0.0, timeout_s) * 1e6))) return false;
  buf.resize(65536);
  const plat::NetStatus st = s.recv_from(buf.data(), buf.size(), len, nullptr);
  return st == plat::NetStatus::kOk || st == plat::NetStatus::kTruncated;
}

bool is_event(const std::uint8_t* p, std::size_t len) {
  return len >= sizeof(fsw::EventPacket) - sizeof(fsw::EventPacket::text) && fsw::get_msg_id(p) == fsw::kEventMid;
}

fsw::EventPacket read_event(const std::uint8_t* p, std::size_t len) {
  fsw::EventPacket ev{};
  std::memcpy(&ev, p, std::min(len, sizeof ev));
  ev.app[sizeof ev.app - 1] = '\0';
  ev.text[sizeof ev.text - 1] = '\0';
  return ev;
}

const char* event_type_name(std::uint8_t t) { return fsw::to_string(static_cast<fsw::EventType>(t)); }

void print_event(const std::uint8_t* p, std::size_t len) {
  const fsw::EventPacket ev = read_event(p, len);
  std::printf("[%10.3f s] %-8s %-10s %3u  %s\n", static_cast<double>(fsw::get_timestamp_us(p)) * 1e-6,
              event_type_name(ev.type), ev.app, ev.event_id, ev.text);
  std::fflush(stdout);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

const fsw::FieldDesc* find_field_suffix(const fsw::MessageDesc& d, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    const std::size_t m = std::strlen(d.fields[i].name);
    if (m >= n && std::strcmp(d.fields[i].name + m - n, suffix) == 0) return &d.fields[i];
  }
  return nullptr;
}

// The ground's next counter: above everything it ever sent, and above the wall clock in
// microseconds, so a lost ground counter file still yields fresh counters.
bool next_counter(const LinkOptions& o, std::uint64_t& counter, std::string& error) {
  ci::CounterFile f(counter_path(o));
  std::uint64_t stored = 0;
  if (!f.load(stored)) {
    error = "cannot read the ground counter file " + f.path();
    return false;
  }
  counter = std::max(stored, unix_now_us());
  if (!f.store(counter + 1)) {
    error = "cannot save the ground counter file " + f.path();
    return false;
  }
  return true;
}

}  // namespace

int cmd_dict(const fsw::MessageDictionary& dict) {
  if (!fsw::write_dictionary_json(dict, "/dev/stdout")) {
    std::fprintf(stderr, "gnd dict: cannot write the dictionary\n");
    return 1;
  }
  return 0;
}

int cmd_keygen(const LinkOptions& opt, std::uint16_t key_id) {
  std::string err;
  const std::string path = key_path(opt);
  const ci::KeyFileStatus st = ci::create_key_file(path, key_id, &err);
  if (st != ci::KeyFileStatus::kOk) {
    std::fprintf(stderr, "gnd keygen: %s\n", err.c_str());
    return 1;
  }
  std::printf("created key %u in %s (mode 0600); install the same file on the aircraft\n", key_id, path.c_str());
  return 0;
}

bool build_uplink(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& name_in,
                  const std::vector<std::string>& args, std::vector<std::uint8_t>& datagram, std::string& error) {
  const std::string name = upper(name_in);
  const fsw::MessageDesc* desc = dict.find_by_name(name.c_str());
  if (desc == nullptr || desc->kind != fsw::MsgKind::kCommand) {
    error = "unknown command '" + name_in + "'; closest:";
    for (const std::string& c : closest_names(dict, name, fsw::MsgKind::kCommand, 3)) error += " " + c;
    return false;
  }
  EncodeResult enc = encode_command(*desc, args);
  if (!enc.ok) {
    error = enc.error;
    return false;
  }
  // A fresh sequence count per command (milliseconds of the wall clock, 14 bits): the flight
  // side quotes it in every verdict about this command (fsw/command_ref.hpp), which is how
  // cmd_send tells its own rejection from any other error.
  fsw::set_sequence(enc.packet.data(), static_cast<std::uint16_t>((unix_now_us() / 1000u) & 0x3FFFu));
  fsw::set_checksum(enc.packet.data(), enc.packet.size());
  if (opt.unsigned_cmd) {
    datagram = enc.packet;
    return true;
  }
  ci::KeyRing ring;
  const std::string path = key_path(opt);
  const ci::KeyFileStatus ks = opt.create_dev_key ? ci::load_or_create_dev_key(path, ring, &error)
                                                  : ci::load_key_file(path, ring, &error);
  if (ks != ci::KeyFileStatus::kOk) return false;
  std::uint64_t counter = 0;
  if (!next_counter(opt, counter, error)) return false;
  // The first key in the file signs; the aircraft may hold several (key rollover).
  datagram.assign(enc.packet.size() + ci::kTrailerBytes, 0);
  const std::size_t n = ci::sign_command(enc.packet.data(), enc.packet.size(), *ring.at(0), counter,
                                         datagram.data(), datagram.size());
  if (n == 0) {
    error = "command too large to sign";
    return false;
  }
  datagram.resize(n);
  return true;
}


int event_verdict(const fsw::CommandRef& sent, bool table_activate, const fsw::EventPacket& ev) {
  fsw::CommandRef ref;
  // Only an event that names this very command (id, function code, sequence count) is a
  // verdict; any other error (another command's rejection, a drop report) is only printed.
  if (!fsw::parse_command_ref(ev.text, ref) || ref != sent) return 0;
  if (ev.type >= static_cast<std::uint8_t>(fsw::EventType::kError)) return -1;
  if (table_activate && ev.event_id == fsw::kEvtExecTableActivated) return 1;
  return 0;
}

namespace {

struct Confirm {
  const fsw::MessageDesc* hk = nullptr;
  const fsw::FieldDesc* cmd_count = nullptr;
  const fsw::FieldDesc* err_count = nullptr;
  std::string app;
  bool have_baseline = false;
  double base_cmd = 0;
  double base_err = 0;
  fsw::CommandRef ref;       // the command as sent: only events tagged with it are verdicts
  bool is_reset = false;     // RESET_COUNTERS zeroes the very counter we watch: use its event
  bool is_table_activate = false;  // EXEC.TABLE_ACTIVATE: the verdict is the owning app's
  bool activation_requested = false;
};

bool read_desc_field(const fsw::MessageDesc& d, const fsw::FieldDesc* f, const std::uint8_t* p, std::size_t len,
                     double& out) {
  return f != nullptr && read_field(d, p, len, f->name, out);
}

// 0: still waiting, 1: accepted, -1: rejected.
int judge_event(Confirm& c, const fsw::EventPacket& ev) {
  if (c.is_reset && upper(ev.app) == c.app && ev.event_id == fsw::kEvtResetCounters) {
    std::printf("ACCEPTED: %s reports counters reset\n", ev.app);
    return 1;
  }
  const int v = event_verdict(c.ref, c.is_table_activate, ev);
  if (v < 0) std::printf("%s by %s: %s\n", c.is_table_activate ? "REFUSED" : "REJECTED", ev.app, ev.text);
  if (v > 0) std::printf("ACTIVATED: %s\n", ev.text);
  return v;
}

int judge(const fsw::MessageDictionary& dict, Confirm& c, const std::uint8_t* p, std::size_t len, bool sent) {
  const fsw::MsgId mid = fsw::get_msg_id(p);
  if (is_event(p, len)) {
    if (!sent) return 0;
    print_event(p, len);
    return judge_event(c, read_event(p, len));
  }
  if (c.hk == nullptr || mid != c.hk->mid) return 0;
  double cmd = 0, err = 0;
  if (!read_desc_field(*c.hk, c.cmd_count, p, len, cmd)) return 0;
  read_desc_field(*c.hk, c.err_count, p, len, err);
  if (!sent || !c.have_baseline) {
    c.have_baseline = true;
    c.base_cmd = cmd;
    c.base_err = err;
    return 0;
  }
  if (cmd != c.base_cmd) {
    if (c.is_table_activate) {
      // The executive took the request; the table is not active until the owning app says so.
      if (!c.activation_requested) std::printf("activation requested: waiting for the owning app's verdict\n");
      c.activation_requested = true;
      return 0;
    }
    std::printf("ACCEPTED: %s %s %.0f -> %.0f\n", c.hk->name, c.cmd_count->name, c.base_cmd, cmd);
    return 1;
  }
  if (c.err_count != nullptr && err > c.base_err) {
    // No tagged event arrived (events are rate-limited per app and id); the counter rose at
    // the app this command went to, which is all the telemetry can say.
    std::printf("REJECTED by %s: %s %.0f -> %.0f (no event naming this command arrived)\n", c.app.c_str(),
                c.err_count->name, c.base_err, err);
    return -1;
  }
  return 0;
}

}  // namespace

int cmd_send(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& name,
             const std::vector<std::string>& args, bool wait) {
  std::vector<std::uint8_t> datagram;
  std::string error;
  if (!build_uplink(dict, opt, name, args, datagram, error)) {
    std::fprintf(stderr, "gnd cmd: %s\n", error.c_str());
    return 2;
  }
  Confirm c;
  c.app = upper(name.substr(0, name.find('.')));
  c.hk = dict.find_by_name((c.app + ".HK").c_str());
  if (!fsw::command_ref_of(datagram.data(), datagram.size(), c.ref)) {
    std::fprintf(stderr, "gnd cmd: %s is shorter than a command header\n", name.c_str());
    return 2;
  }
  const std::string uname = upper(name);
  c.is_reset = uname.size() > 15 && uname.compare(uname.size() - 15, 15, ".RESET_COUNTERS") == 0;
  c.is_table_activate = uname == "EXEC.TABLE_ACTIVATE";
  if (c.hk != nullptr) {
    c.cmd_count = find_field_suffix(*c.hk, "cmd_count");
    c.err_count = find_field_suffix(*c.hk, "cmd_error_count");
    if (c.err_count == nullptr) c.err_count = find_field_suffix(*c.hk, "err_count");
  }
  plat::UdpSocket listener;
  bool listening = false;
  if (wait) {
    listening = open_listener(opt, listener, error);
    if (!listening) std::fprintf(stderr, "gnd cmd: %s; sending without confirmation\n", error.c_str());
  }
  std::vector<std::uint8_t> buf;
  std::size_t len = 0;
  // Baseline: the target's current command counter, from its next housekeeping packet.
  const auto t0 = Clock::now();
  while (listening && !c.have_baseline && c.cmd_count != nullptr && seconds_since(t0) < opt.timeout_s) {
    if (receive(listener, buf, len, opt.timeout_s - seconds_since(t0))) judge(dict, c, buf.data(), len, false);
  }
  plat::UdpSocket tx;
  plat::Endpoint to;
  if (!plat::Endpoint::parse(opt.host.c_str(), opt.cmd_port, to) || tx.open(plat::Endpoint::any(0), false) != plat::NetStatus::kOk ||
      tx.send_to(to, datagram.data(), datagram.size()) != plat::NetStatus::kOk) {
    std::fprintf(stderr, "gnd cmd: cannot send to %s:%u\n", opt.host.c_str(), opt.cmd_port);
    return 1;
  }
  std::printf("sent %s (%zu bytes%s, seq %u) to %s:%u\n", upper(name).c_str(), datagram.size(),
              opt.unsigned_cmd ? ", UNSIGNED" : ", signed", static_cast<unsigned>(c.ref.sequence), opt.host.c_str(),
              opt.cmd_port);
  if (!listening) return 0;
  const auto t1 = Clock::now();
  while (seconds_since(t1) < opt.timeout_s) {
    if (!receive(listener, buf, len, opt.timeout_s - seconds_since(t1))) continue;
    const int verdict = judge(dict, c, buf.data(), len, true);
    if (verdict != 0) return verdict > 0 ? 0 : 1;
  }
  if (c.activation_requested) {
    std::printf("NOT CONFIRMED: activation requested, but no verdict from the owning app within %.1f s\n",
                opt.timeout_s);
  } else {
    std::printf("NOT CONFIRMED: no %s housekeeping change or event naming this command within %.1f s\n",
                c.hk != nullptr ? c.hk->name : (c.app + ".HK").c_str(), opt.timeout_s);
  }
  return 3;
}

int cmd_tlm(const fsw::MessageDictionary& dict, const LinkOptions& opt, bool events_only, double duration_s,
            const TlmView& view) {
  plat::UdpSocket s;
  std::string error;
  if (!open_listener(opt, s, error)) {
    std::fprintf(stderr, "gnd: %s\n", error.c_str());
    return 1;
  }
  std::map<fsw::MsgId, std::vector<std::uint8_t>> latest;
  std::map<fsw::MsgId, std::uint32_t> counts;
  std::uint32_t unknown = 0;
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  const auto t0 = Clock::now();
  auto last_draw = Clock::now();
  auto draw = [&]() {
    if (events_only) return;
    if (tty) std::printf("\033[2J\033[H");
    std::printf("---- telemetry at %.1f s (%zu packet types, %u unknown) ----\n", seconds_since(t0), latest.size(), unknown);
    for (const auto& kv : latest) {
      const fsw::MessageDesc* d = find_telemetry(dict, kv.first);
      if (d == nullptr || !view.filter.packet_shown(*d)) continue;
      const std::string text = render_packet(*d, decode_fields(*d, kv.second.data(), kv.second.size()), counts[kv.first],
                                             static_cast<double>(fsw::get_timestamp_us(kv.second.data())) * 1e-6,
                                             view.filter, view.full, view.width_chars);
      std::fputs(text.c_str(), stdout);
    }
    std::fflush(stdout);
  };
  std::vector<std::uint8_t> buf;
  std::size_t len = 0;
  while (duration_s <= 0 || seconds_since(t0) < duration_s) {
    const double wait = duration_s > 0 ? std::min(0.2, duration_s - seconds_since(t0)) : 0.2;
    if (receive(s, buf, len, wait) && len >= fsw::kPrimaryHeaderSize) {
      const fsw::MsgId mid = fsw::get_msg_id(buf.data());
      if (is_event(buf.data(), len)) {
        print_event(buf.data(), len);
      } else if (find_telemetry(dict, mid) != nullptr && fsw::get_total_length(buf.data()) == len) {
        latest[mid].assign(buf.begin(), buf.begin() + static_cast<long>(len));
        ++counts[mid];
      } else {
        ++unknown;
      }
    }
    if (std::chrono::duration<double>(Clock::now() - last_draw).count() >= 1.0) {
      last_draw = Clock::now();
      draw();
    }
  }
  draw();
  return 0;
}

int cmd_record(const LinkOptions& opt, const std::string& file, double duration_s) {
  plat::UdpSocket s;
  std::string error;
  RecordWriter w;
  if (!open_listener(opt, s, error) || !w.open(file, &error)) {
    std::fprintf(stderr, "gnd record: %s\n", error.c_str());
    return 1;
  }
  std::uint64_t n = 0;
  std::vector<std::uint8_t> buf;
  std::size_t len = 0;
  const auto t0 = Clock::now();
  while (duration_s <= 0 || seconds_since(t0) < duration_s) {
    const double wait = duration_s > 0 ? std::min(0.2, duration_s - seconds_since(t0)) : 0.2;
    if (!receive(s, buf, len, wait)) continue;
    if (!w.write(unix_now_us(), buf.data(), len)) {
      std::fprintf(stderr, "gnd record: write to %s failed\n", file.c_str());
      return 1;
    }
    ++n;
  }
  std::printf("recorded %llu datagrams to %s\n", static_cast<unsigned long long>(n), file.c_str());
  return 0;
}

int cmd_replay(const fsw::MessageDictionary& dict, const std::string& file, const std::string& to_host,
               std::uint16_t to_port, double speed, bool print) {
  RecordReader r;
  std::string error;
  if (!r.open(file, &error)) {
    std::fprintf(stderr, "gnd replay: %s\n", error.c_str());
    return 1;
  }
  plat::UdpSocket tx;
  plat::Endpoint to;
  if (!print && (!plat::Endpoint::parse(to_host.c_str(), to_port, to) ||
                 tx.open(plat::Endpoint::any(0), false) != plat::NetStatus::kOk)) {
    std::fprintf(stderr, "gnd replay: cannot send to %s:%u\n", to_host.c_str(), to_port);
    return 1;
  }
  Record rec;
  std::uint64_t first_us = 0, n = 0;
  const auto t0 = Clock::now();
  bool truncated = false;
  while (r.next(rec, &truncated)) {
    if (n == 0) first_us = rec.rx_unix_us;
    ++n;
    if (print) {
      if (rec.bytes.size() < fsw::kPrimaryHeaderSize) continue;
      const fsw::MsgId mid = fsw::get_msg_id(rec.bytes.data());
      if (is_event(rec.bytes.data(), rec.bytes.size())) {
        print_event(rec.bytes.data(), rec.bytes.size());
        continue;
      }
      const fsw::MessageDesc* d = find_telemetry(dict, mid);
      std::printf("%s (0x%04X) %zu bytes\n", d ? d->name : "unknown", mid, rec.bytes.size());
      if (d == nullptr) continue;
      for (const FieldValue& v : decode_fields(*d, rec.bytes.data(), rec.bytes.size())) {
        if (!v.is_text) std::printf("    %-28s %s %s\n", v.name.c_str(), format_value(v).c_str(), v.unit.c_str());
      }
      continue;
    }
    if (speed > 0) {
      const double due_s = static_cast<double>(rec.rx_unix_us - first_us) * 1e-6 / speed;
      const double ahead = due_s - seconds_since(t0);
      if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    }
    tx.send_to(to, rec.bytes.data(), rec.bytes.size());
  }
  if (truncated) std::fprintf(stderr, "gnd replay: %s ends with a truncated record\n", file.c_str());
  if (!print) std::printf("replayed %llu datagrams to %s:%u\n", static_cast<unsigned long long>(n), to_host.c_str(), to_port);
  return 0;
}

namespace {

struct Series {
  std::string label;
  std::string unit;
  std::vector<double> t_s;
  std::vector<double> v;
};

// "APP.PKT.field" -> packet name (longest dictionary prefix) and field name.
bool split_field(const fsw::MessageDictionary& dict, const std::string& spec, const fsw::MessageDesc*& desc,
                 std::string& field) {
  desc = nullptr;
  for (std::size_t dot = spec.find('.'); dot != std::string::npos; dot = spec.find('.', dot + 1)) {
    const fsw::MessageDesc* d = dict.find_by_name(upper(spec.substr(0, dot)).c_str());
    if (d != nullptr && d->kind == fsw::MsgKind::kTelemetry) {
      desc = d;
      field = spec.substr(dot + 1);
    }
  }
  return desc != nullptr;
}

bool draw_plot(const Series& s, const std::string& path) {
  const int w = 900, h = 450, left = 90, right = 20, top = 40, bottom = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto [tmin_it, tmax_it] = std::minmax_element(s.t_s.begin(), s.t_s.end());
  const auto [vmin_it, vmax_it] = std::minmax_element(s.v.begin(), s.v.end());
  double t0 = *tmin_it, t1 = *tmax_it, v0 = *vmin_it, v1 = *vmax_it;
  if (t1 - t0 < 1e-9) t1 = t0 + 1;
  if (v1 - v0 < 1e-12) { v0 -= 0.5; v1 += 0.5; }
  auto px = [&](double t, double v) {
    return cv::Point(left + static_cast<int>((t - t0) / (t1 - t0) * (w - left - right)),
                     h - bottom - static_cast<int>((v - v0) / (v1 - v0) * (h - top - bottom)));
  };
  cv::rectangle(img, cv::Point(left, top), cv::Point(w - right, h - bottom), cv::Scalar(0, 0, 0), 1);
  std::vector<cv::Point> pts;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) pts.push_back(px(s.t_s[i], s.v[i]));
  cv::polylines(img, pts, false, cv::Scalar(200, 80, 0), 2, cv::LINE_AA);
  for (const cv::Point& p : pts) cv::circle(img, p, 2, cv::Scalar(200, 80, 0), -1);
  char text[128];
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  std::snprintf(text, sizeof text, "%s [%s]", s.label.c_str(), s.unit.empty() ? "-" : s.unit.c_str());
  cv::putText(img, text, cv::Point(left, 25), font, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(text, sizeof text, "%.6g", v1);
  cv::putText(img, text, cv::Point(5, top + 5), font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(text, sizeof text, "%.6g", v0);
  cv::putText(img, text, cv::Point(5, h - bottom), font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(text, sizeof text, "%.3f s", t0);
  cv::putText(img, text, cv::Point(left, h - bottom + 20), font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(text, sizeof text, "%.3f s  (mission time)", t1);
  cv::putText(img, text, cv::Point(w - right - 220, h - bottom + 20), font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  try {
    return cv::imwrite(path, img);
  } catch (...) {
    return false;
  }
}

}  // namespace

int cmd_plot(const fsw::MessageDictionary& dict, const std::string& file, const std::vector<std::string>& fields,
             const std::string& out_dir) {
  std::vector<Series> series(fields.size());
  std::vector<const fsw::MessageDesc*> descs(fields.size());
  std::vector<std::string> names(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!split_field(dict, fields[i], descs[i], names[i])) {
      std::fprintf(stderr, "gnd plot: '%s' is not PACKET.field; closest packets:", fields[i].c_str());
      for (const std::string& c : closest_names(dict, upper(fields[i]), fsw::MsgKind::kTelemetry, 3)) {
        std::fprintf(stderr, " %s", c.c_str());
      }
      std::fprintf(stderr, "\n");
      return 2;
    }
    series[i].label = fields[i];
  }
  RecordReader r;
  std::string error;
  if (!r.open(file, &error)) {
    std::fprintf(stderr, "gnd plot: %s\n", error.c_str());
    return 1;
  }
  Record rec;
  while (r.next(rec)) {
    if (rec.bytes.size() < fsw::kTlmHeaderSize) continue;
    const fsw::MsgId mid = fsw::get_msg_id(rec.bytes.data());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = 0;
      if (mid != descs[i]->mid || !read_field(*descs[i], rec.bytes.data(), rec.bytes.size(), names[i], v)) continue;
      series[i].t_s.push_back(static_cast<double>(fsw::get_timestamp_us(rec.bytes.data())) * 1e-6);
      series[i].v.push_back(v);
    }
  }
  ::mkdir(out_dir.c_str(), 0755);
  int rc = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (series[i].v.empty()) {
      std::fprintf(stderr, "gnd plot: no samples of %s in %s (is the field name right? %s fields:", fields[i].c_str(),
                   file.c_str(), descs[i]->name);
      for (std::uint16_t k = 0; k < descs[i]->field_count; ++k) std::fprintf(stderr, " %s", descs[i]->fields[k].name);
      std::fprintf(stderr, ")\n");
      rc = 2;
      continue;
    }
    std::string fname = fields[i];
    for (char& ch : fname) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    const std::string path = out_dir + "/" + fname + ".png";
    if (!draw_plot(series[i], path)) {
      std::fprintf(stderr, "gnd plot: cannot write %s\n", path.c_str());
      rc = 1;
      continue;
    }
    std::printf("%s: %zu samples -> %s\n", fields[i].c_str(), series[i].v.size(), path.c_str());
  }
  return rc;
}

namespace {

bool save_image(const std::string& dir, const to::ImageReassembler& r) {
  char name[64];
  std::snprintf(name, sizeof name, "/image_%06u.jpg", r.image_id());
  std::ofstream out(dir + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(r.image()), static_cast<std::streamsize>(r.image_bytes()));
  return static_cast<bool>(out);
}

void feed_image(const fsw::MessageDictionary& dict, const std::string& dir, to::ImageReassembler& r,
                const std::uint8_t* p, std::size_t len) {
  if (len < fsw::kTlmHeaderSize) return;
  const fsw::MessageDesc* d = find_telemetry(dict, fsw::get_msg_id(p));
  to::SegmentView seg;
  if (d == nullptr || !segment_from_packet(*d, p, len, seg)) return;
  if (r.add(seg) == to::SegmentResult::kComplete) {
    if (save_image(dir, r)) {
      std::printf("image %u: %zu bytes\n", r.image_id(), r.image_bytes());
    } else {
      std::fprintf(stderr, "gnd images: cannot write image %u in %s\n", r.image_id(), dir.c_str());
    }
  }
}

}  // namespace

int cmd_images(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& dir, double duration_s, const std::string& from_file) {
  ::mkdir(dir.c_str(), 0755);
  to::ImageReassembler r;
  std::string error;
  if (!from_file.empty()) {
    RecordReader rd;
    if (!rd.open(from_file, &error)) {
      std::fprintf(stderr, "gnd images: %s\n", error.c_str());
      return 1;
    }
    Record rec;
    while (rd.next(rec)) feed_image(dict, dir, r, rec.bytes.data(), rec.bytes.size());
  } else {
    plat::UdpSocket s;
    if (!open_listener(opt, s, error)) {
      std::fprintf(stderr, "gnd images: %s\n", error.c_str());
      return 1;
    }
    std::vector<std::uint8_t> buf;
    std::size_t len = 0;
    const auto t0 = Clock::now();
    while (duration_s <= 0 || seconds_since(t0) < duration_s) {
      const double wait = duration_s > 0 ? std::min(0.2, duration_s - seconds_since(t0)) : 0.2;
      if (receive(s, buf, len, wait)) feed_image(dict, dir, r, buf.data(), len);
    }
  }
  r.flush();
  std::printf("%u images saved in %s, %u lost (missing segments)\n", r.images_complete(), dir.c_str(), r.images_lost());
  return 0;
}

bool table_command(const fsw::MessageDictionary& dict, const std::string& action, const std::string& app,
                   const std::string& file, std::string& name, std::vector<std::string>& args) {
  // The table service's ground commands belong to the executive (0x1800 block). gnd
  // uses them by name from the dictionary, so it follows whatever the framework defines.
  name = "EXEC.TABLE_" + upper(action);
  args.clear();
  const fsw::MessageDesc* d = dict.find_by_name(name.c_str());
  if (d == nullptr) return false;
  for (std::uint16_t i = 0; i < d->field_count; ++i) {
    const std::string f = d->fields[i].name;
    if (f == "app" || f == "table") args.push_back(f + "=" + app);
    // Every field must be given; an empty file lets the flight side pick its default
    // (dump: <table>.toml).
    if (f == "file" || f == "path") args.push_back(f + "=" + file);
  }
  return true;
}

int cmd_table(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& action,
              const std::string& app, const std::string& file) {
  std::string name;
  std::vector<std::string> args;
  if (!table_command(dict, action, app, file, name, args)) {
    std::fprintf(stderr,
                 "gnd table: the flight software defines no %s command (the executive's table service "
                 "commands are not in this build's dictionary)\n", name.c_str());
    return 2;
  }
  return cmd_send(dict, opt, name, args, true);
}

}  // namespace gnd
