// libFuzzer target for the command ingest parser: arbitrary datagrams must never crash,
// read out of bounds or produce an accepted command that breaks the catalog's rules.
#include <cstdlib>
#include <cstring>

#include "ci_validator.hpp"

namespace {

struct Fixture {
  ci::CommandCatalog catalog;
  ci::KeyRing keys;
  ci::CommandValidator auth_validator{catalog, keys, nullptr};
  ci::CommandValidator bench_validator{catalog, keys, nullptr};
  Fixture() {
    if (!ci::crypto_init()) std::abort();
    catalog.add(0x1880, 0, 8);
    catalog.add(0x1880, 1, 8);
    catalog.add(0x1881, 2, 16);
    catalog.add(0x1890, 5, 64);
    ci::Key k;
    k.id = 1;
    for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(i);
    keys.add(k);
    ci::ValidatorConfig flight;
    flight.max_packet_bytes = 512;
    ci::ValidatorConfig bench = flight;
    bench.allow_unauthenticated = true;
    if (!auth_validator.init(flight, nullptr) || !bench_validator.init(bench, nullptr)) std::abort();
  }
};

void check(const ci::Verdict& v, const ci::CommandCatalog& catalog, const std::uint8_t* out) {
  if (!v.ok()) return;
  const ci::CommandSpec* spec = catalog.find(v.mid, v.function_code);
  if (spec == nullptr || spec->size != v.command_bytes) std::abort();
  if (ci::packet_xor(out, v.command_bytes) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fx;
  static std::uint8_t out[512];
  // Copy into an exact-size heap block so ASan catches any read past the datagram.
  std::uint8_t* copy = static_cast<std::uint8_t*>(std::malloc(size == 0 ? 1 : size));
  if (copy == nullptr) return 0;
  if (size > 0) std::memcpy(copy, data, size);
  check(fx.auth_validator.validate(copy, size, out, sizeof out), fx.catalog, out);
  check(fx.bench_validator.validate(copy, size, out, sizeof out), fx.catalog, out);
  std::free(copy);
  return 0;
}
