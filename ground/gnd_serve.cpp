// gnd serve: HTTP routes, access control, the telemetry ingest thread and the per-browser
// Server-Sent Events streams. Logic lives in gnd_console.* (state, queues, JSON),
// gnd_serve_cmd.* (commanding) and gnd_serve_replay.* (recordings).
#include "gnd_serve.hpp"

#include <httplib.h>
#include <sodium.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <regex>
#include <thread>

#include "ci_auth.hpp"
#include "gnd_codec.hpp"
#include "gnd_console.hpp"
#include "gnd_console_assets.hpp"
#include "gnd_serve_cmd.hpp"
#include "gnd_serve_replay.hpp"

namespace gnd {

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::uint64_t now_unix_us() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

// Resident and peak memory of this process (kB), for the page and the flood test.
void memory_kb(long& rss_kb, long& peak_kb) {
  rss_kb = peak_kb = -1;
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) rss_kb = std::atol(line.c_str() + 6);
    if (line.rfind("VmHWM:", 0) == 0) peak_kb = std::atol(line.c_str() + 6);
  }
}

// The browsers' streams. Each has its own bounded queue; drops are counted per stream and
// in total (closed streams included).
class Hub {
 public:
  Hub(std::size_t depth, std::size_t max_clients) : depth_(depth), max_clients_(max_clients) {}
  std::shared_ptr<StreamQueue> add() {
    std::lock_guard<std::mutex> lock(mu_);
    if (clients_.size() >= max_clients_) return nullptr;
    clients_.push_back(std::make_shared<StreamQueue>(depth_));
    return clients_.back();
  }
  void remove(const std::shared_ptr<StreamQueue>& q) {
    std::lock_guard<std::mutex> lock(mu_);
    q->close();
    closed_drops_ += q->dropped();
    clients_.erase(std::remove(clients_.begin(), clients_.end(), q), clients_.end());
  }
  void broadcast(const std::string& msg) {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& q : clients_) (void)q->push(msg);
  }
  void close_all() {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& q : clients_) q->close();
  }
  std::size_t clients() const {
    std::lock_guard<std::mutex> lock(mu_);
    return clients_.size();
  }
  std::uint64_t drops_total() const {
    std::lock_guard<std::mutex> lock(mu_);
    std::uint64_t n = closed_drops_;
    for (const auto& q : clients_) n += q->dropped();
    return n;
  }

 private:
  const std::size_t depth_;
  const std::size_t max_clients_;
  mutable std::mutex mu_;
  std::vector<std::shared_ptr<StreamQueue>> clients_;
  std::uint64_t closed_drops_ = 0;
};

bool read_token(const std::string& path, std::string& token, std::string& error) {
  std::ifstream in(ci::expand_home(path));
  if (!in || !std::getline(in, token)) {
    error = "cannot read the access token file " + path;
    return false;
  }
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
  if (token.size() < 16) {
    error = "the access token in " + path + " is shorter than 16 characters";
    return false;
  }
  return true;
}

std::string random_token() {
  unsigned char raw[16];
  randombytes_buf(raw, sizeof raw);
  char hex[2 * sizeof raw + 1];
  sodium_bin2hex(hex, sizeof hex, raw, sizeof raw);
  return hex;
}

bool same_secret(const std::string& a, const std::string& b) {
  return a.size() == b.size() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string cookie_value(const httplib::Request& req, const std::string& name) {
  const std::string cookies = req.get_header_value("Cookie");
  const std::string key = name + "=";
  for (std::size_t at = cookies.find(key); at != std::string::npos; at = cookies.find(key, at + 1)) {
    if (at == 0 || cookies[at - 1] == ' ' || cookies[at - 1] == ';') {
      const std::size_t end = cookies.find(';', at);
      return cookies.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
    }
  }
  return "";
}

struct Server {
  const fsw::MessageDictionary& dict;
  LinkOptions link;
  ServeOptions opt;
  std::string token;  // "" = no token needed (loopback without --token-file)
  std::string dict_json;
  ConsoleState state;
  Hub hub;
  std::unique_ptr<CommandRunner> runner;
  std::unique_ptr<ReplayPlayer> player;
  std::string link_text;
  std::atomic<std::uint32_t> kernel_drops{0};  // telemetry lost before gnd read it (socket queue full)

  Server(const fsw::MessageDictionary& d, const LinkOptions& l, const ServeOptions& o)
      : dict(d), link(l), opt(o), state(d, o.images_kept, o.events_kept), hub(o.queue_depth, o.max_clients) {}

  bool authorised(const httplib::Request& req) const {
    // Without a token (loopback only) the page must also be addressed by a loopback name:
    // another site's page reaching this port through DNS rebinding carries its own name.
    if (token.empty()) return loopback_host(req.get_header_value("Host"));
    const std::string bearer = req.get_header_value("Authorization");
    if (bearer.rfind("Bearer ", 0) == 0 && same_secret(bearer.substr(7), token)) return true;
    if (same_secret(cookie_value(req, "gnd_token"), token)) return true;
    return req.has_param("token") && same_secret(req.get_param_value("token"), token);
  }

  void ingest(const std::uint8_t* p, std::size_t len, std::uint64_t rx_us) {
    std::vector<std::string> msgs;
    state.ingest(p, len, rx_us, msgs);
    for (const std::string& m : msgs) hub.broadcast(m);
  }

  std::string status_json(const StreamQueue* q) const {
    const ConsoleCounters c = state.counters();
    long rss = 0, peak = 0;
    memory_kb(rss, peak);
    std::string o = "{\"k\":\"s\",\"now\":" + std::to_string(now_unix_us() / 1000) +
                    ",\"mode\":" + json_string(player ? "replay" : "live") + ",\"link\":" + json_string(link_text) +
                    ",\"datagrams\":" + std::to_string(c.datagrams) + ",\"telemetry\":" + std::to_string(c.telemetry) +
                    ",\"events\":" + std::to_string(c.events) + ",\"unknown\":" + std::to_string(c.unknown) +
                    ",\"malformed\":" + std::to_string(c.malformed) + ",\"images\":" + std::to_string(c.images) +
                    ",\"images_lost\":" + std::to_string(c.images_lost) + ",\"clients\":" + std::to_string(hub.clients()) +
                    ",\"drops_total\":" + std::to_string(hub.drops_total()) +
                    ",\"kernel_drops\":" + std::to_string(kernel_drops.load()) + ",\"rss_kb\":" + std::to_string(rss) +
                    ",\"peak_kb\":" + std::to_string(peak) + ",\"commanding\":" + (runner ? "true" : "false") +
                    ",\"counts\":" + state.packet_counts_json();
    if (q != nullptr) {
      o += ",\"drops\":" + std::to_string(q->dropped()) + ",\"queue\":" + std::to_string(q->depth()) +
           ",\"queue_cap\":" + std::to_string(q->capacity());
    }
    if (player) o += ",\"replay\":" + player->status_json();
    return o + "}";
  }
};

bool valid_operator(const std::string& s) {
  static const std::regex ok(R"([A-Za-z0-9 ._-]{1,32})");
  return std::regex_match(s, ok);
}

void reply(httplib::Response& res, int status, const std::string& json) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(json, "application/json");
}

void error_reply(httplib::Response& res, int status, const std::string& text) {
  reply(res, status, "{\"error\":" + json_string(text) + "}");
}

// A state-changing request: authorised, sent by the page's own script (the custom header
// cannot be sent cross-site without a CORS preflight, which this server never grants), and
// naming its operator. Returns the operator's "who" text, or "" after an error reply.
std::string check_post(Server& s, const httplib::Request& req, httplib::Response& res) {
  if (!s.authorised(req)) {
    error_reply(res, 401, "access token required");
    return "";
  }
  if (req.get_header_value("X-Gnd-Console") != "1") {
    error_reply(res, 403, "requests must come from the console page");
    return "";
  }
  const std::string op = req.has_param("operator") ? req.get_param_value("operator") : "";
  if (!valid_operator(op)) {
    error_reply(res, 400, "operator: 1-32 letters, digits, space, '.', '_' or '-'");
    return "";
  }
  return op + " @" + req.remote_addr;
}

void add_command_routes(httplib::Server& http, Server& s) {
  http.Post("/api/cmd", [&s](const httplib::Request& req, httplib::Response& res) {
    const std::string who = check_post(s, req, res);
    if (who.empty()) return;
    if (!s.runner) return error_reply(res, 403, "replay: commanding is off");
    const std::string name = req.get_param_value("name");
    const fsw::MessageDesc* d = s.dict.find_by_name(name.c_str());
    if (d == nullptr || d->kind != fsw::MsgKind::kCommand) return error_reply(res, 400, "unknown command '" + name + "'");
    CommandRequest cr;
    cr.who = who;
    cr.argv = {"cmd", name};
    cr.summary = name;
    for (std::size_t i = 0; i < req.get_param_value_count("arg"); ++i) {
      cr.argv.push_back(req.get_param_value("arg", i));
      cr.summary += " " + cr.argv.back();
    }
    // The same check gnd cmd makes before it signs: refuse bad arguments here, with its text.
    const EncodeResult enc = encode_command(*d, std::vector<std::string>(cr.argv.begin() + 2, cr.argv.end()));
    if (!enc.ok) return error_reply(res, 400, enc.error);
    std::string error;
    const std::uint32_t id = s.runner->start(cr, error);
    if (id == 0) return error_reply(res, 503, error);
    reply(res, 202, "{\"id\":" + std::to_string(id) + "}");
  });
  http.Post("/api/table", [&s](const httplib::Request& req, httplib::Response& res) {
    const std::string who = check_post(s, req, res);
    if (who.empty()) return;
    if (!s.runner) return error_reply(res, 403, "replay: commanding is off");
    static const std::regex app_ok(R"([A-Za-z0-9_]{1,32})");
    static const std::regex file_ok(R"([A-Za-z0-9_][A-Za-z0-9_./-]{0,95})");
    const std::string action = req.get_param_value("action");
    const std::string app = req.get_param_value("app");
    const std::string file = req.get_param_value("file");
    if (action != "load" && action != "activate" && action != "dump") {
      return error_reply(res, 400, "action: load, activate or dump");
    }
    if (!std::regex_match(app, app_ok)) return error_reply(res, 400, "app: a table or app name");
    if ((action == "load" || !file.empty()) && (!std::regex_match(file, file_ok) || file.find("..") != std::string::npos)) {
      return error_reply(res, 400, "file: NAME.toml or staging/NAME.toml (no '..')");
    }
    CommandRequest cr;
    cr.who = who;
    cr.argv = {"table", action, app};
    if (!file.empty() && action != "activate") cr.argv.push_back(file);
    cr.summary = "table " + action + " " + app + (cr.argv.size() > 3 ? " " + file : "");
    std::string error;
    const std::uint32_t id = s.runner->start(cr, error);
    if (id == 0) return error_reply(res, 503, error);
    reply(res, 202, "{\"id\":" + std::to_string(id) + "}");
  });
}

void add_routes(httplib::Server& http, Server& s) {
  for (const ConsoleAsset& a : console_assets()) {
    const std::string path = std::string("/") + (std::string(a.name) == "index.html" ? "" : a.name);
    http.Get(path, [&s, a](const httplib::Request& req, httplib::Response& res) {
      if (!s.authorised(req)) return error_reply(res, 401, "access token required: open /?token=...");
      // A token given in the address becomes a cookie the page's requests carry.
      if (!s.token.empty() && req.has_param("token")) {
        res.set_header("Set-Cookie", "gnd_token=" + s.token + "; HttpOnly; SameSite=Strict; Path=/");
      }
      res.set_header("Cache-Control", "no-cache");
      res.set_content(std::string(a.data, a.size), a.mime);
    });
  }
  http.Get("/api/dict", [&s](const httplib::Request& req, httplib::Response& res) {
    if (!s.authorised(req)) return error_reply(res, 401, "access token required");
    reply(res, 200, s.dict_json);
  });
  http.Get("/api/snapshot", [&s](const httplib::Request& req, httplib::Response& res) {
    if (!s.authorised(req)) return error_reply(res, 401, "access token required");
    const std::string cmds = s.runner ? s.runner->history_json() : "[]";
    reply(res, 200, "{\"state\":" + s.state.snapshot_json() + ",\"commands\":" + cmds + ",\"status\":" +
                        s.status_json(nullptr) + "}");
  });
  http.Get("/api/status", [&s](const httplib::Request& req, httplib::Response& res) {
    if (!s.authorised(req)) return error_reply(res, 401, "access token required");
    reply(res, 200, s.status_json(nullptr));
  });
  http.Get(R"(/api/image/(\d+))", [&s](const httplib::Request& req, httplib::Response& res) {
    if (!s.authorised(req)) return error_reply(res, 401, "access token required");
    std::string jpeg;
    if (!s.state.image(static_cast<std::uint32_t>(std::stoul(req.matches[1].str())), jpeg)) {
      return error_reply(res, 404, "image no longer kept");
    }
    res.set_header("Cache-Control", "max-age=3600");
    res.set_content(jpeg, "image/jpeg");
  });
  http.Get("/api/stream", [&s](const httplib::Request& req, httplib::Response& res) {
    if (!s.authorised(req)) return error_reply(res, 401, "access token required");
    std::shared_ptr<StreamQueue> q = s.hub.add();
    if (!q) return error_reply(res, 503, "too many consoles connected");
    auto last_status = std::make_shared<std::chrono::steady_clock::time_point>();
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [&s, q, last_status](std::size_t, httplib::DataSink& sink) {
          std::string out;
          q->pop_sse(out, 512, 100);
          const auto now = std::chrono::steady_clock::now();
          if (now - *last_status >= std::chrono::seconds(1)) {
            *last_status = now;
            out += "data: " + s.status_json(q.get()) + "\n\n";
          }
          if (!out.empty() && !sink.write(out.data(), out.size())) return false;
          return !q->closed();
        },
        [&s, q](bool) { s.hub.remove(q); });
  });
  http.Post("/api/replay", [&s](const httplib::Request& req, httplib::Response& res) {
    if (check_post(s, req, res).empty()) return;
    if (!s.player) return error_reply(res, 400, "not serving a recording");
    std::string error;
    const double v = req.has_param("value") ? std::atof(req.get_param_value("value").c_str()) : 0;
    if (!s.player->control(req.get_param_value("action"), v, error)) return error_reply(res, 400, error);
    reply(res, 200, s.player->status_json());
  });
  add_command_routes(http, s);
}

// Receives one datagram with recvmsg so the kernel's drop counter (SO_RXQ_OVFL: datagrams
// lost because the socket queue was full) comes with it. False when nothing is queued.
bool receive_counting_drops(int fd, std::vector<std::uint8_t>& buf, std::size_t& len, std::uint32_t& kernel_drops) {
  iovec iov{buf.data(), buf.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr h{};
  h.msg_iov = &iov;
  h.msg_iovlen = 1;
  h.msg_control = control;
  h.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd, &h, MSG_DONTWAIT);
  if (n < 0) return false;
  len = static_cast<std::size_t>(n);
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::memcpy(&kernel_drops, CMSG_DATA(c), sizeof kernel_drops);
    }
  }
  return true;
}

void live_ingest(Server& s, plat::UdpSocket& sock) {
  std::vector<std::uint8_t> buf(65536);
  const int one = 1;
  if (::setsockopt(sock.fd(), SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
    std::fprintf(stderr, "gnd serve: SO_RXQ_OVFL refused: kernel drops will not be counted\n");
  }
  std::uint32_t kernel_drops = 0;
  while (!g_stop) {
    if (!sock.wait_readable(100000)) continue;
    // Drain what is queued before waiting again (bounded: at most 4096 per pass).
    for (int i = 0; i < 4096; ++i) {
      std::size_t len = 0;
      if (!receive_counting_drops(sock.fd(), buf, len, kernel_drops)) break;
      s.kernel_drops = kernel_drops;
      const std::uint64_t rx = now_unix_us();
      if (s.runner) s.runner->relay(buf.data(), len);
      s.ingest(buf.data(), len, rx);
    }
  }
}

bool is_loopback(const std::string& addr) { return addr.rfind("127.", 0) == 0 || addr == "localhost"; }

}  // namespace

int cmd_serve(const fsw::MessageDictionary& dict, const LinkOptions& link, const ServeOptions& opt) {
  if (sodium_init() < 0) {
    std::fprintf(stderr, "gnd serve: libsodium failed to start\n");
    return 1;
  }
  auto s = std::make_unique<Server>(dict, link, opt);
  if (!is_loopback(opt.bind_address) && !opt.allow_remote) {
    std::fprintf(stderr, "gnd serve: binding %s serves beyond this machine: add --allow-remote (an access token is then required)\n",
                 opt.bind_address.c_str());
    return 2;
  }
  std::string error;
  if (!opt.token_file.empty() && !read_token(opt.token_file, s->token, error)) {
    std::fprintf(stderr, "gnd serve: %s\n", error.c_str());
    return 2;
  }
  if (opt.allow_remote && s->token.empty()) s->token = random_token();
  s->dict_json = page_dictionary_json(dict);

  plat::UdpSocket sock;
  if (!opt.replay_file.empty()) {
    s->player = std::make_unique<ReplayPlayer>();
    if (!s->player->load(opt.replay_file, error)) {
      std::fprintf(stderr, "gnd serve: %s\n", error.c_str());
      return 1;
    }
    s->link_text = "replay " + opt.replay_file;
  } else {
    if (!open_listener(link, sock, error)) {
      std::fprintf(stderr, "gnd serve: %s\n", error.c_str());
      return 1;
    }
    (void)sock.set_recv_buffer(4 << 20);
    const std::string log = opt.command_log.empty() ? ci::expand_home("~/.local/share/quadfsw/console_commands.log")
                                                    : ci::expand_home(opt.command_log);
    char exe[4096];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) {
      std::fprintf(stderr, "gnd serve: cannot find its own executable for commanding\n");
      return 1;
    }
    exe[n] = '\0';
    Server* sp = s.get();
    s->runner = std::make_unique<CommandRunner>(link, exe, log, [sp](const std::string& m) { sp->hub.broadcast(m); });
    s->link_text = "telemetry udp " + std::to_string(link.tlm_port) + ", commands " + link.host + ":" +
                   std::to_string(link.cmd_port);
  }

  httplib::Server http;
  const std::size_t threads = opt.max_clients + 8;  // one per open stream, plus requests
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  http.set_payload_max_length(64 * 1024);
  // cpp-httplib prefers brotli when the browser offers it, at brotli's slowest quality: an
  // 84 kB dictionary then took over a second on a loaded machine. gzip is offered instead.
  // (The request is the server's own object; the handler only narrows this header.)
  http.set_pre_routing_handler([](const httplib::Request& req, httplib::Response&) {
    auto& r = const_cast<httplib::Request&>(req);
    const std::string enc = r.get_header_value("Accept-Encoding");
    r.headers.erase("Accept-Encoding");
    if (enc.find("gzip") != std::string::npos) r.headers.emplace("Accept-Encoding", "gzip");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  add_routes(http, *s);
  if (!http.bind_to_port(opt.bind_address.c_str(), opt.port)) {
    std::fprintf(stderr, "gnd serve: cannot listen on %s:%u (in use?)\n", opt.bind_address.c_str(), opt.port);
    return 1;
  }
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  ::signal(SIGPIPE, SIG_IGN);
  std::thread http_thread([&http] { http.listen_after_bind(); });
  std::printf("gnd serve: console on http://%s:%u/%s%s (%s)\n", opt.bind_address.c_str(), opt.port,
              s->token.empty() ? "" : "?token=", s->token.c_str(), s->link_text.c_str());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  std::thread stopper([&opt, t0] {
    while (!g_stop) {
      if (opt.duration_s > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= opt.duration_s) g_stop = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  if (s->player) {
    Server* sp = s.get();
    s->player->start([sp](const std::uint8_t* p, std::size_t len, std::uint64_t rx) { sp->ingest(p, len, rx); },
                     [sp] {
                       sp->state.reset();
                       sp->hub.broadcast("{\"k\":\"r\"}");
                     });
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    s->player->stop();
  } else {
    live_ingest(*s, sock);
  }
  stopper.join();
  s->hub.close_all();
  http.stop();
  http_thread.join();
  const ConsoleCounters c = s->state.counters();
  std::printf("gnd serve: %llu datagrams (%llu telemetry, %llu events, %llu unknown, %llu malformed), %llu stream drops\n",
              static_cast<unsigned long long>(c.datagrams), static_cast<unsigned long long>(c.telemetry),
              static_cast<unsigned long long>(c.events), static_cast<unsigned long long>(c.unknown),
              static_cast<unsigned long long>(c.malformed), static_cast<unsigned long long>(s->hub.drops_total()));
  return 0;
}

}  // namespace gnd
