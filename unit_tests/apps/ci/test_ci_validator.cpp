// Command ingest validation: one test per rejection reason, in the pipeline's order, plus
// the acceptance path, the bench switch and replay protection across a restart.
#include <CppUTest/TestHarness.h>

#include "ci_validator.hpp"
#include "test_helpers.hpp"

using ci::Reject;
using ci_test::plain_cmd;
using ci_test::signed_cmd;

namespace {
constexpr std::uint16_t kMid = 0x1880;
constexpr std::uint16_t kArgMid = 0x1881;
}

TEST_GROUP(CiValidator) {
  ci::CommandCatalog catalog;
  ci::KeyRing keys;
  ci::Key key = ci_test::test_key(7, 3);
  ci::ValidatorConfig flight;
  std::uint8_t out[1024];

  void setup() override {
    CHECK_TRUE(ci::crypto_init());
    CHECK_TRUE(catalog.add(kMid, 0, 8));
    CHECK_TRUE(catalog.add(kMid, 1, 8));
    CHECK_TRUE(catalog.add(kArgMid, 3, 8 + 12));
    CHECK_TRUE(keys.add(key));
    flight.max_packet_bytes = 256;
    flight.allow_unauthenticated = false;
  }

  Reject run(ci::CommandValidator& v, const std::vector<std::uint8_t>& p) {
    return v.validate(p.data(), p.size(), out, sizeof out).reason;
  }

  void check_single_rejection(ci::CommandValidator& v, Reject expected) {
    const auto& c = v.counters();
    CHECK_EQUAL(1u, c.rejected);
    CHECK_EQUAL(0u, c.accepted);
    CHECK_EQUAL(1u, c.by_reason[static_cast<std::size_t>(expected)]);
  }
};

TEST(CiValidator, AcceptsSignedCommandAndStripsTrailer) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(kArgMid, 3, 12), key, 10);
  const ci::Verdict verdict = v.validate(p.data(), p.size(), out, sizeof out);
  CHECK_EQUAL(static_cast<int>(Reject::kNone), static_cast<int>(verdict.reason));
  CHECK_EQUAL(20u, verdict.command_bytes);
  CHECK_TRUE(verdict.authenticated);
  CHECK_EQUAL(10u, verdict.counter);
  // The app sees a plain cFS command: flag clear, length 20-7, valid checksum, same args.
  CHECK_EQUAL(3, out[6]);
  CHECK_EQUAL(13, out[5]);
  CHECK_EQUAL(0, ci::packet_xor(out, 20));
  CHECK_EQUAL(0xA5, out[19]);
  CHECK_EQUAL(1u, v.counters().accepted);
  CHECK_EQUAL(10u, v.last_counter());
}

TEST(CiValidator, RejectsTooShort) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  std::vector<std::uint8_t> p = {0x18, 0x80, 0xC0, 0x00, 0x00};
  CHECK_EQUAL(static_cast<int>(Reject::kTooShort), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kTooShort);
  CHECK_EQUAL(static_cast<int>(Reject::kTooShort),
              static_cast<int>(v.validate(nullptr, 0, out, sizeof out).reason));
}

TEST(CiValidator, RejectsTooLong) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = plain_cmd(kMid, 0, 300);
  CHECK_EQUAL(static_cast<int>(Reject::kTooLong), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kTooLong);
}

TEST(CiValidator, RejectsTelemetryOrBadVersionHeader) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto tlm = plain_cmd(0x0880, 0, 8);  // telemetry type bit clear
  CHECK_EQUAL(static_cast<int>(Reject::kBadHeader), static_cast<int>(run(v, tlm)));
  auto version = plain_cmd(kMid, 0, 0);
  version[0] |= 0x20;  // version 1
  ci::write_checksum(version.data(), version.size());
  CHECK_EQUAL(static_cast<int>(Reject::kBadHeader), static_cast<int>(run(v, version)));
  CHECK_EQUAL(2u, v.counters().by_reason[static_cast<std::size_t>(Reject::kBadHeader)]);
}

TEST(CiValidator, RejectsLengthFieldDisagreeingWithDatagram) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(kMid, 0, 0), key, 1);
  p.push_back(0);  // one byte more than the header says
  CHECK_EQUAL(static_cast<int>(Reject::kLengthMismatch), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kLengthMismatch);
}

TEST(CiValidator, RejectsUnknownMessageId) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(0x18FE, 0, 0), key, 1);
  CHECK_EQUAL(static_cast<int>(Reject::kUnknownMsgId), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kUnknownMsgId);
}

TEST(CiValidator, RejectsBadChecksum) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(kMid, 0, 0), key, 1);
  p[7] ^= 0x01;
  CHECK_EQUAL(static_cast<int>(Reject::kBadChecksum), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kBadChecksum);
}

TEST(CiValidator, FlightRejectsUnauthenticatedCfsCommand) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = plain_cmd(kMid, 0, 0);
  CHECK_EQUAL(static_cast<int>(Reject::kNotAuthenticated), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kNotAuthenticated);
}

TEST(CiValidator, BenchSwitchAcceptsUnauthenticatedCfsCommand) {
  ci::CommandValidator v(catalog, keys, nullptr);
  ci::ValidatorConfig bench = flight;
  bench.allow_unauthenticated = true;
  CHECK_TRUE(v.init(bench, nullptr));
  auto p = plain_cmd(kArgMid, 3, 12);
  const ci::Verdict verdict = v.validate(p.data(), p.size(), out, sizeof out);
  CHECK_TRUE(verdict.ok());
  CHECK_FALSE(verdict.authenticated);
  CHECK_EQUAL(20u, verdict.command_bytes);
  // A packet that claims a trailer is still checked in full on the bench.
  auto forged = signed_cmd(plain_cmd(kMid, 0, 0), ci_test::test_key(7, 99), 5);
  CHECK_EQUAL(static_cast<int>(Reject::kBadMac), static_cast<int>(run(v, forged)));
}

TEST(CiValidator, RejectsUnknownKey) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(kMid, 0, 0), ci_test::test_key(8, 3), 1);
  CHECK_EQUAL(static_cast<int>(Reject::kUnknownKey), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kUnknownKey);
}

TEST(CiValidator, RejectsWrongMacAndTamperedArguments) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto wrong_key = signed_cmd(plain_cmd(kMid, 0, 0), ci_test::test_key(7, 4), 1);
  CHECK_EQUAL(static_cast<int>(Reject::kBadMac), static_cast<int>(run(v, wrong_key)));
  // Attacker flips an argument byte and fixes the checksum: MAC must catch it.
  auto tampered = signed_cmd(plain_cmd(kArgMid, 3, 12), key, 2);
  tampered[10] ^= 0x40;
  ci::write_checksum(tampered.data(), tampered.size());
  CHECK_EQUAL(static_cast<int>(Reject::kBadMac), static_cast<int>(run(v, tampered)));
  // ... or raises the counter to get past replay protection.
  auto bumped = signed_cmd(plain_cmd(kMid, 0, 0), key, 3);
  bumped[bumped.size() - 33] ^= 0x10;
  ci::write_checksum(bumped.data(), bumped.size());
  CHECK_EQUAL(static_cast<int>(Reject::kBadMac), static_cast<int>(run(v, bumped)));
  CHECK_EQUAL(3u, v.counters().by_reason[static_cast<std::size_t>(Reject::kBadMac)]);
  CHECK_EQUAL(0u, v.last_counter());
}

TEST(CiValidator, RejectsReplayedAndOldCounters) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto first = signed_cmd(plain_cmd(kMid, 0, 0), key, 100);
  CHECK_TRUE(v.validate(first.data(), first.size(), out, sizeof out).ok());
  CHECK_EQUAL(static_cast<int>(Reject::kReplay), static_cast<int>(run(v, first)));
  auto old = signed_cmd(plain_cmd(kMid, 0, 0), key, 99);
  CHECK_EQUAL(static_cast<int>(Reject::kReplay), static_cast<int>(run(v, old)));
  auto next = signed_cmd(plain_cmd(kMid, 0, 0), key, 101);
  CHECK_TRUE(v.validate(next.data(), next.size(), out, sizeof out).ok());
  CHECK_EQUAL(2u, v.counters().by_reason[static_cast<std::size_t>(Reject::kReplay)]);
  CHECK_EQUAL(2u, v.counters().accepted);
}

TEST(CiValidator, RejectsUnknownFunctionCode) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(kMid, 9, 0), key, 1);
  CHECK_EQUAL(static_cast<int>(Reject::kBadFunctionCode), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kBadFunctionCode);
}

TEST(CiValidator, RejectsWrongArgumentLength) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto p = signed_cmd(plain_cmd(kArgMid, 3, 11), key, 1);
  CHECK_EQUAL(static_cast<int>(Reject::kBadArgLength), static_cast<int>(run(v, p)));
  check_single_rejection(v, Reject::kBadArgLength);
  // A rejected command does not consume its counter.
  auto good = signed_cmd(plain_cmd(kArgMid, 3, 12), key, 1);
  CHECK_TRUE(v.validate(good.data(), good.size(), out, sizeof out).ok());
}

TEST(CiValidator, ReplayRejectedAcrossRestart) {
  const std::string dir = ci_test::make_temp_dir();
  CHECK_FALSE(dir.empty());
  ci::CounterFile file(dir + "/state/ci_last_counter");
  auto cmd = signed_cmd(plain_cmd(kMid, 0, 0), key, 4242);
  {
    ci::CommandValidator v(catalog, keys, &file);
    CHECK_TRUE(v.init(flight, nullptr));
    CHECK_TRUE(v.validate(cmd.data(), cmd.size(), out, sizeof out).ok());
    CHECK_EQUAL(0u, v.counters().counter_persist_errors);
  }
  {
    ci::CommandValidator restarted(catalog, keys, &file);
    CHECK_TRUE(restarted.init(flight, nullptr));
    CHECK_EQUAL(4242u, restarted.last_counter());
    CHECK_EQUAL(static_cast<int>(Reject::kReplay), static_cast<int>(run(restarted, cmd)));
    auto next = signed_cmd(plain_cmd(kMid, 0, 0), key, 4243);
    CHECK_TRUE(restarted.validate(next.data(), next.size(), out, sizeof out).ok());
  }
  ci_test::remove_tree(dir);
}

TEST(CiValidator, UnreadableCounterFileRefusesAuthenticatedCommands) {
  const std::string dir = ci_test::make_temp_dir();
  ci::CounterFile file(dir + "/bad_counter");
  FILE* f = std::fopen(file.path().c_str(), "w");
  CHECK_TRUE(f != nullptr);
  std::fputs("not a number\n", f);
  std::fclose(f);
  ci::CommandValidator v(catalog, keys, &file);
  std::string err;
  CHECK_FALSE(v.init(flight, &err));
  CHECK_TRUE(err.find("counter") != std::string::npos);
  auto cmd = signed_cmd(plain_cmd(kMid, 0, 0), key, 1);
  CHECK_EQUAL(static_cast<int>(Reject::kReplay), static_cast<int>(run(v, cmd)));
  ci_test::remove_tree(dir);
}

TEST(CiValidator, ResetCountersKeepsAntiReplayState) {
  ci::CommandValidator v(catalog, keys, nullptr);
  CHECK_TRUE(v.init(flight, nullptr));
  auto cmd = signed_cmd(plain_cmd(kMid, 0, 0), key, 50);
  CHECK_TRUE(v.validate(cmd.data(), cmd.size(), out, sizeof out).ok());
  v.reset_counters();
  CHECK_EQUAL(0u, v.counters().accepted);
  CHECK_EQUAL(static_cast<int>(Reject::kReplay), static_cast<int>(run(v, cmd)));
}

TEST(CiValidator, CatalogRefusesDuplicatesAndOverflow) {
  ci::CommandCatalog c;
  CHECK_TRUE(c.add(0x1810, 0, 8));
  CHECK_FALSE(c.add(0x1810, 0, 8));
  CHECK_FALSE(c.add(0x1810, 1, 4));     // smaller than a header
  CHECK_FALSE(c.add(0x1810, 0x80, 8));  // function code has 7 bits
  CHECK_TRUE(c.known_mid(0x1810));
  CHECK_FALSE(c.known_mid(0x1811));
}
