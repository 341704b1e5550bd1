// Keys and counter files: creation with safe permissions, parsing, refusal of bad files.
#include <CppUTest/TestHarness.h>

#include <sys/stat.h>

#include <fstream>

#include "ci_auth.hpp"
#include "test_helpers.hpp"

TEST_GROUP(CiAuth) {
  std::string dir;
  void setup() override {
    CHECK_TRUE(ci::crypto_init());
    dir = ci_test::make_temp_dir();
    CHECK_FALSE(dir.empty());
  }
  void teardown() override { ci_test::remove_tree(dir); }
  void write_file(const std::string& path, const std::string& text, mode_t mode) {
    std::ofstream(path) << text;
    CHECK_EQUAL(0, ::chmod(path.c_str(), mode));
  }
};

TEST(CiAuth, CreatedKeyIsPrivateAndLoads) {
  const std::string path = dir + "/sub/dev.key";
  std::string err;
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk), static_cast<int>(ci::create_key_file(path, 3, &err)));
  struct stat st {};
  CHECK_EQUAL(0, ::stat(path.c_str(), &st));
  CHECK_EQUAL(0600, static_cast<int>(st.st_mode & 0777));
  ci::KeyRing ring;
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk), static_cast<int>(ci::load_key_file(path, ring, &err)));
  CHECK_EQUAL(1u, ring.size());
  CHECK_TRUE(ring.find(3) != nullptr);
  // Never overwrite an existing key: that would lock the ground out.
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kExists), static_cast<int>(ci::create_key_file(path, 3, &err)));
}

TEST(CiAuth, TwoCreatedKeysDiffer) {
  ci::KeyRing a, b;
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk),
              static_cast<int>(ci::load_or_create_dev_key(dir + "/a.key", a, nullptr)));
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk),
              static_cast<int>(ci::load_or_create_dev_key(dir + "/b.key", b, nullptr)));
  CHECK_FALSE(a.find(1)->bytes == b.find(1)->bytes);
  // Second call loads the same key rather than making a new one.
  ci::KeyRing again;
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk),
              static_cast<int>(ci::load_or_create_dev_key(dir + "/a.key", again, nullptr)));
  CHECK_TRUE(a.find(1)->bytes == again.find(1)->bytes);
}

TEST(CiAuth, RefusesWorldReadableKey) {
  const std::string path = dir + "/open.key";
  write_file(path, "1 " + std::string(64, 'a') + "\n", 0644);
  ci::KeyRing ring;
  std::string err;
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kBadPermissions), static_cast<int>(ci::load_key_file(path, ring, &err)));
  CHECK_TRUE(err.find("chmod 600") != std::string::npos);
  CHECK_EQUAL(0u, ring.size());
}

TEST(CiAuth, RefusesMalformedKeyLines) {
  ci::KeyRing ring;
  std::string err;
  write_file(dir + "/short.key", "1 abcd\n", 0600);
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kMalformed), static_cast<int>(ci::load_key_file(dir + "/short.key", ring, &err)));
  CHECK_TRUE(err.find(":1:") != std::string::npos);
  write_file(dir + "/hex.key", "# comment\n2 " + std::string(63, 'a') + "g\n", 0600);
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kMalformed), static_cast<int>(ci::load_key_file(dir + "/hex.key", ring, &err)));
  write_file(dir + "/empty.key", "# nothing\n", 0600);
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kMalformed), static_cast<int>(ci::load_key_file(dir + "/empty.key", ring, &err)));
  write_file(dir + "/dup.key", "2 " + std::string(64, 'a') + "\n2 " + std::string(64, 'b') + "\n", 0600);
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kMalformed), static_cast<int>(ci::load_key_file(dir + "/dup.key", ring, &err)));
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kMissing), static_cast<int>(ci::load_key_file(dir + "/none.key", ring, &err)));
  CHECK_TRUE(err.find("gnd keygen") != std::string::npos);
}

TEST(CiAuth, MacDependsOnEveryInput) {
  const ci::Key key = ci_test::test_key(1, 0);
  const std::uint8_t hdr[8] = {0x18, 0x80, 0xC0, 0, 0, 1, 0x80, 0x55};
  std::uint8_t hdr_other_checksum[8] = {0x18, 0x80, 0xC0, 0, 0, 1, 0x80, 0x12};
  const std::uint8_t args[2] = {1, 2};
  std::uint8_t m1[32], m2[32];
  ci::compute_mac(key, hdr, args, 2, 1, 5, m1);
  ci::compute_mac(key, hdr_other_checksum, args, 2, 1, 5, m2);
  CHECK_TRUE(ci::mac_equal(m1, m2));  // checksum byte is outside the MAC by design
  ci::compute_mac(key, hdr, args, 2, 1, 6, m2);
  CHECK_FALSE(ci::mac_equal(m1, m2));
  ci::compute_mac(key, hdr, args, 2, 2, 5, m2);
  CHECK_FALSE(ci::mac_equal(m1, m2));
  ci::compute_mac(key, hdr, args, 1, 1, 5, m2);
  CHECK_FALSE(ci::mac_equal(m1, m2));
}

TEST(CiAuth, CounterFileRoundTripAndMissingReadsZero) {
  ci::CounterFile f(dir + "/c/counter");
  std::uint64_t v = 99;
  CHECK_TRUE(f.load(v));
  CHECK_EQUAL(0u, v);
  CHECK_TRUE(f.store(18446744073709551000ull));
  CHECK_TRUE(f.load(v));
  CHECK_TRUE(v == 18446744073709551000ull);
}

TEST(CiAuth, PersisterWritesNewestCounterOffThePath) {
  ci::CounterFile f(dir + "/p/counter");
  ci::CounterPersister p;
  CHECK_TRUE(p.start(&f, false));
  for (std::uint64_t v = 1; v <= 1000; ++v) p.request(v);
  p.request(5);  // never moves the stored value backwards
  p.stop();
  std::uint64_t v = 0;
  CHECK_TRUE(f.load(v));
  CHECK_EQUAL(1000u, v);
  CHECK_EQUAL(0u, p.failures());
  CHECK_TRUE(p.writes() >= 1);
}

TEST(CiAuth, PersisterCountsWriteFailures) {
  ci::CounterFile f("/proc/no_such_dir/counter");
  ci::CounterPersister p;
  CHECK_TRUE(p.start(&f, false));
  p.request(3);
  p.stop();
  CHECK_EQUAL(1u, p.failures());
}
