#include <CppUTest/TestHarness.h>

#include "fsw/msg.hpp"

TEST_GROUP(Msg){};

TEST(Msg, CommandChecksumRoundTrip) {
  struct {
    fsw::CmdHeader hdr;
    std::uint8_t arg[4];
  } cmd;
  fsw::init_cmd(cmd, fsw::make_cmd_mid(0x10), 2);
  CHECK_TRUE(fsw::checksum_valid(&cmd, sizeof cmd));
  cmd.arg[0] ^= 1;
  CHECK_FALSE(fsw::checksum_valid(&cmd, sizeof cmd));
}
