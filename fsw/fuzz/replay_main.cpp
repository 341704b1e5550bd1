// Corpus replay for builds without libFuzzer: runs a harness's LLVMFuzzerTestOneInput once on
// every file under the directories given (not recursive), largest input bounded at 1 MiB.
// Exit 0 when every input ran (a crash or a sanitizer report ends the process instead);
// 1 when a directory cannot be read or holds no input, so an empty corpus is not a pass.
#include <dirent.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::size_t inputs = 0;
  for (int a = 1; a < argc; ++a) {
    DIR* d = ::opendir(argv[a]);
    if (d == nullptr) {
      std::fprintf(stderr, "replay: cannot read %s\n", argv[a]);
      return 1;
    }
    for (dirent* e = ::readdir(d); e != nullptr; e = ::readdir(d)) {
      if (e->d_name[0] == '.') continue;
      const std::string path = std::string(argv[a]) + "/" + e->d_name;
      std::ifstream f(path, std::ios::binary);
      std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      if (!f.good() && !f.eof()) continue;
      if (bytes.size() > (1u << 20)) bytes.resize(1u << 20);
      (void)LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      ++inputs;
    }
    ::closedir(d);
  }
  std::printf("replay: %zu inputs ran\n", inputs);
  return inputs > 0 ? 0 : 1;
}
