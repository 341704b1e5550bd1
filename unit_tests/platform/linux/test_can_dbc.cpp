// Parses platform/linux/can/quadfsw.dbc and checks that the code's message map agrees with
// it field by field: the DBC file is the one source of truth for the CAN bus.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plat/quadfsw_can.hpp"

namespace {
struct DbcSignal {
  std::string name;
  int start = 0, length = 0;
  bool little_endian = true, is_signed = false;
  double scale = 0, offset = 0, min = 0, max = 0;
};
struct DbcMessage {
  unsigned id = 0;
  std::string name;
  int dlc = 0;
  std::vector<DbcSignal> signals;
};

std::vector<DbcMessage> parse_dbc(const std::string& path) {
  std::vector<DbcMessage> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "BO_") {
      DbcMessage m;
      std::string name;
      ss >> m.id >> name >> m.dlc;
      if (!name.empty() && name.back() == ':') name.pop_back();
      m.name = name;
      out.push_back(m);
    } else if (tag == "SG_" && !out.empty()) {
      // SG_ name : start|len@order sign (scale,offset) [min|max] "unit" receivers
      DbcSignal s;
      char order = 0, sign = 0;
      char name[64] = {};
      const char* p = line.c_str();
      const int n = std::sscanf(p, " SG_ %63s : %d|%d@%c%c (%lf,%lf) [%lf|%lf]", name, &s.start,
                                &s.length, &order, &sign, &s.scale, &s.offset, &s.min, &s.max);
      if (n == 9) {
        s.name = name;
        s.little_endian = order == '1';
        s.is_signed = sign == '-';
        out.back().signals.push_back(s);
      }
    }
  }
  return out;
}

std::string dbc_path() {
  const char* root = std::getenv("FSW_SOURCE_ROOT");
  return std::string(root ? root : ".") + "/platform/linux/can/quadfsw.dbc";
}
}  // namespace

TEST_GROUP(CanDbc) {};

TEST(CanDbc, EveryDbcMessageIsInTheCodeWithTheSameLayout) {
  const std::vector<DbcMessage> dbc = parse_dbc(dbc_path());
  CHECK_EQUAL(static_cast<size_t>(plat::can::kMessageCount), dbc.size());
  for (const DbcMessage& dm : dbc) {
    const plat::can::Message* cm = plat::can::find_message(dm.id);
    CHECK_TEXT(cm != nullptr, dm.name.c_str());
    STRCMP_EQUAL(dm.name.c_str(), cm->name);
    CHECK_EQUAL(dm.dlc, cm->dlc);
    CHECK_EQUAL(dm.signals.size(), static_cast<size_t>(cm->signal_count));
    for (size_t i = 0; i < dm.signals.size(); ++i) {
      const DbcSignal& ds = dm.signals[i];
      const plat::can::Signal& cs = cm->signals[i];
      STRCMP_EQUAL(ds.name.c_str(), cs.name);
      CHECK_TEXT(ds.little_endian, ds.name.c_str());
      CHECK_EQUAL(ds.start, cs.start_bit);
      CHECK_EQUAL(ds.length, cs.length_bits);
      CHECK_EQUAL(ds.is_signed, cs.is_signed);
      DOUBLES_EQUAL(ds.scale, cs.scale, 1e-12);
      DOUBLES_EQUAL(ds.offset, cs.offset, 1e-12);
      DOUBLES_EQUAL(ds.min, cs.min, 1e-9);
      DOUBLES_EQUAL(ds.max, cs.max, 1e-9);
      CHECK_TEXT(cs.start_bit + cs.length_bits <= cm->dlc * 8, ds.name.c_str());
    }
  }
}

TEST(CanDbc, NamedIdConstantsMatchTheDbc) {
  const std::vector<DbcMessage> dbc = parse_dbc(dbc_path());
  auto id_of = [&](const char* name) -> unsigned {
    for (const DbcMessage& m : dbc) if (m.name == name) return m.id;
    return 0xFFFFFFFFu;
  };
  CHECK_EQUAL(plat::can::kIdEscKill, id_of("ESC_KILL"));
  CHECK_EQUAL(plat::can::kIdEscArm, id_of("ESC_ARM"));
  CHECK_EQUAL(plat::can::kIdImuAccel, id_of("IMU_ACCEL"));
  CHECK_EQUAL(plat::can::kIdImuGyro, id_of("IMU_GYRO"));
  CHECK_EQUAL(plat::can::kIdAttCmd, id_of("ATT_CMD"));
  CHECK_EQUAL(plat::can::kIdEscStatus, id_of("ESC_STATUS"));
  // The kill frame must win arbitration against everything else on the bus.
  for (const DbcMessage& m : dbc) CHECK(m.id >= plat::can::kIdEscKill);
}

TEST(CanDbc, RangesAreRepresentableInTheRawField) {
  for (std::uint8_t i = 0; i < plat::can::kMessageCount; ++i) {
    const plat::can::Message* m = plat::can::kAllMessages[i];
    for (std::uint8_t k = 0; k < m->signal_count; ++k) {
      const plat::can::Signal& s = m->signals[k];
      const double raw_max = s.is_signed ? std::ldexp(1.0, s.length_bits - 1) - 1 : std::ldexp(1.0, s.length_bits) - 1;
      const double raw_min = s.is_signed ? -std::ldexp(1.0, s.length_bits - 1) : 0.0;
      CHECK_TEXT((s.max - s.offset) / s.scale <= raw_max + 1e-6, s.name);
      CHECK_TEXT((s.min - s.offset) / s.scale >= raw_min - 1e-6, s.name);
    }
  }
}
