// The command line on hostile configuration files: fast, clear, exit code 2.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace heliadapt {
namespace {

using testing::MakeTempDir;
using testing::WriteText;

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ConfigCliTest, RejectsDevZeroAndADuplicateKeyWithExitCode2) {
  const std::string dir = MakeTempDir("config_limits_cli");
  const auto start = std::chrono::steady_clock::now();
  const testing::CliResult zero = testing::RunCli({"trim", "--config", "/dev/zero", "--out", dir + "/a"});
  EXPECT_EQ(zero.exit_code, 2) << zero.out << zero.err;
  EXPECT_TRUE(Contains(zero.out + zero.err, "not a regular file")) << zero.out << zero.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  WriteText(dir + "/dup.yaml",
            "model: {params: xcell60, perturb: {m_e: {scale: 1.2}, m_e: {scale: 5}}}\n"
            "trim: {maneuver: {kind: hover}}\n");
  const testing::CliResult dup = testing::RunCli({"trim", "--config", dir + "/dup.yaml", "--out", dir + "/b"});
  EXPECT_EQ(dup.exit_code, 2) << dup.out << dup.err;
  EXPECT_TRUE(Contains(dup.out + dup.err, "duplicate key 'm_e'")) << dup.out << dup.err;
}

}  // namespace
}  // namespace heliadapt
