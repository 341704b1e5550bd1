// libFuzzer: the executive's own command dispatch (EXEC.NOOP .. EXEC.TABLE_DUMP) as the bus
// delivers it, on a lockstep executive with one table-owning app (heartbeat is not linked:
// the app below owns a one-parameter table). Input: one command packet; when the first byte
// is odd the message id is forced to the executive's and the checksum made valid, so the
// table service's argument parsing (names, paths, load, activate, dump) is reached.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fsw/executive.hpp"

namespace {

const fsw::ParamDesc kParams[] = {{"gain", fsw::ParamType::kFloat, "", 0.0, 10.0, false, "a gain"}};
const fsw::TableSchema kSchema = {"fz_tbl", "fz.toml", "fuzz table", kParams, 1, nullptr, 0};

class TableApp final : public fsw::App {
 public:
  TableApp() : fsw::App("fz"), table_(kSchema) {}
  fsw::Status init(fsw::AppContext& ctx) override {
    char path[256];
    if (!table_path(kSchema.file, path, sizeof path)) return fsw::Status::kError;
    return (table_.load(path, ctx.events, name()) == fsw::TableStatus::kOk && table_.activate()) ? fsw::Status::kOk
                                                                                                 : fsw::Status::kError;
  }
  void cycle(std::uint64_t) override {
    if (table_.pending() && !table_.activate()) table_.discard_pending();
  }

 private:
  fsw::Table table_;
};

std::unique_ptr<fsw::App> make_table_app() { return std::unique_ptr<fsw::App>(new TableApp()); }

void write_file(const std::string& path, const char* text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) std::abort();
  std::fputs(text, f);
  std::fclose(f);
}

struct Rig {
  std::string dir;
  std::string staging, dump;
  fsw::AppRegistry reg;
  fsw::Executive* exec = nullptr;
  Rig() {
    char tmpl[] = "/tmp/fsw_exec_fuzz_XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) std::abort();
    dir = tmpl;
    staging = dir + "/staging";
    dump = dir + "/dump";
    ::mkdir(staging.c_str(), 0755);
    write_file(dir + "/schedule.toml",
               "minor_frame_hz = 100\nminor_frames = 1\n[[entry]]\napp = \"exec\"\nrate_hz = 100\nbudget_us = 5000\n"
               "[[entry]]\napp = \"fz\"\nrate_hz = 100\nbudget_us = 5000\n");
    write_file(dir + "/startup.toml", "[frame_pool]\nslots = 1\nwidth = 16\nheight = 16\n[[app]]\nname = \"fz\"\n");
    write_file(dir + "/fz.toml", "gain = 1.0\n");
    write_file(staging + "/fz.toml", "gain = 2.0\n");
    if (!reg.add("fz", &make_table_app)) std::abort();
    static fsw::ExecOptions o;
    o.tables_dir = dir.c_str();
    o.staging_dir = staging.c_str();
    o.dump_dir = dump.c_str();
    o.lockstep = true;
    o.events.console = std::getenv("FUZZ_EVENTS") != nullptr;  // start-up problems, when asked
    exec = new fsw::Executive(reg, o);
    if (exec->start() != fsw::Status::kOk) std::abort();
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Rig rig;
  if (size < 2) return 0;
  const bool fix = (data[0] & 1u) != 0;
  std::vector<std::uint8_t> pkt(data + 1, data + size);
  if (fix && pkt.size() >= fsw::kCmdHeaderSize) {
    pkt[0] = static_cast<std::uint8_t>(fsw::kExecCmdMid >> 8);
    pkt[1] = static_cast<std::uint8_t>(fsw::kExecCmdMid & 0xFF);
    (void)fsw::set_total_length(pkt.data(), pkt.size());
    fsw::set_checksum(pkt.data(), pkt.size());
  }
  (void)rig.exec->sb().publish(pkt.data(), pkt.size());
  (void)rig.exec->run_lockstep(10000);  // one minor frame: exec, then the table's owner
  return 0;
}
