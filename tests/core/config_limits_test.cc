// What YAML's Node API lets through silently and the configuration reader must not: repeated
// keys, further documents, alias bombs, huge or endless files.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/config.h"
#include "core/input_file.h"
#include "core/yaml_scan.h"
#include "tests/support/cli_runner.h"

namespace heliadapt {
namespace {

using testing::MakeTempDir;
using testing::SourcePath;
using testing::WriteText;

/// The InputError that parsing `text` throws (fails the test when none is thrown).
InputError ParseError(const std::string& text) {
  try {
    ConfigNode::Parse(text, "t.yaml");
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ConfigLimitsTest, DuplicateKeyInAFlowMapNamesTheKeyAndBothLines) {
  const InputError error = ParseError(
      "model:\n"
      "  params: xcell60\n"
      "  perturb: {m_e: {scale: 1.2},\n"
      "            m_e: {scale: 5}}\n");
  EXPECT_EQ(error.file(), "t.yaml");
  EXPECT_EQ(error.line(), 4);
  EXPECT_EQ(error.key(), "model.perturb.m_e");
  EXPECT_TRUE(Contains(error.problem(), "duplicate key 'm_e' at lines 3 and 4")) << error.what();
}

TEST(ConfigLimitsTest, DuplicateKeyOnOneLineNamesBothColumns) {
  const InputError error = ParseError("perturb: {m_e: {scale: 1.2}, m_e: {scale: 5}}\n");
  EXPECT_EQ(error.line(), 1);
  EXPECT_EQ(error.key(), "perturb.m_e");
  EXPECT_TRUE(Contains(error.problem(), "twice on line 1 (columns 11 and 30)")) << error.what();
}

TEST(ConfigLimitsTest, DuplicateTopLevelAndNestedBlockKeys) {
  const InputError top = ParseError("model: xcell60\ntrim: {}\nmodel: mambo\n");
  EXPECT_EQ(top.line(), 3);
  EXPECT_EQ(top.key(), "model");
  EXPECT_TRUE(Contains(top.problem(), "lines 1 and 3")) << top.what();

  const InputError nested = ParseError(
      "trim:\n"
      "  schedule:\n"
      "    points:\n"
      "      - {kind: hover}\n"
      "      - kind: straight\n"
      "        forward: 5\n"
      "        kind: turn\n");
  EXPECT_EQ(nested.line(), 7);
  EXPECT_EQ(nested.key(), "trim.schedule.points[1].kind");
  EXPECT_TRUE(Contains(nested.problem(), "lines 5 and 7")) << nested.what();
}

TEST(ConfigLimitsTest, TheSameKeyInDifferentMapsIsFine) {
  const ConfigNode root =
      ConfigNode::Parse("a: {x: 1, y: 2}\nb: {x: 3}\nlist: [{x: 1}, {x: 2}]\nanchored: &v {x: 1}\nagain: *v\n",
                        "t.yaml");
  EXPECT_EQ(root.Child("b").Get<int>("x"), 3);
  EXPECT_EQ(root.Child("again").Get<int>("x"), 1);
}

TEST(ConfigLimitsTest, KeyThatIsNotTextIsAnError) {
  const InputError error = ParseError("a: 1\n? [1, 2]\n: 3\n");
  EXPECT_TRUE(Contains(error.problem(), "a key must be a text value")) << error.what();
}

TEST(ConfigLimitsTest, SecondDocumentIsAnError) {
  const InputError error = ParseError("model: xcell60\n---\nmodel: mambo\n");
  EXPECT_EQ(error.line(), 2);  // the '---' that starts it
  EXPECT_TRUE(Contains(error.problem(), "second YAML document")) << error.what();
  // A `---` before the only document is the usual document start.
  EXPECT_EQ(ConfigNode::Parse("---\nmodel: xcell60\n", "t.yaml").Get<std::string>("model"), "xcell60");
}

TEST(ConfigLimitsTest, AliasBombFailsFastWithAClearMessage) {
  // 9 levels of 10 aliases: 10^9 values once expanded, in under 1 kB.
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ", " : "") + prev;
    text += "]\n";
  }
  ASSERT_LT(text.size(), 1024u);
  const auto start = std::chrono::steady_clock::now();
  const InputError error = ParseError(text);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.2);
  EXPECT_TRUE(Contains(error.problem(), "aliases")) << error.what();
  EXPECT_GT(error.line(), 1);
}

TEST(ConfigLimitsTest, ModestAliasesAreAccepted) {
  const ConfigNode root = ConfigNode::Parse("base: &b {scale: 1.2}\nm_e: *b\nIyy: *b\n", "t.yaml");
  EXPECT_DOUBLE_EQ(root.Child("Iyy").Get<double>("scale"), 1.2);
}

TEST(ConfigLimitsTest, DeepNestingIsAnError) {
  std::string text = "a: ";
  for (int i = 0; i < 100; ++i) text += "[";
  for (int i = 0; i < 100; ++i) text += "]";
  const InputError error = ParseError(text + "\n");
  EXPECT_TRUE(Contains(error.problem(), "levels deep")) << error.what();
}

TEST(ConfigLimitsTest, TextLargerThanTheLimitIsAnError) {
  const InputError error = ParseError("a: \"" + std::string(kMaxConfigBytes, 'x') + "\"\n");
  EXPECT_TRUE(Contains(error.problem(), "limited to 4 MiB")) << error.what();
}

TEST(ConfigLimitsTest, DevZeroFolderPipeAndHugeFileFailFast) {
  const auto start = std::chrono::steady_clock::now();
  auto load_error = [](const std::string& path) {
    try {
      ConfigNode::LoadFile(path);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(Contains(load_error("/dev/zero"), "not a regular file")) << load_error("/dev/zero");
  const std::string dir = MakeTempDir("config_limits");
  EXPECT_TRUE(Contains(load_error(dir), "is a folder")) << load_error(dir);
  const std::string fifo = dir + "/fifo.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_TRUE(Contains(load_error(fifo), "not a regular file")) << load_error(fifo);
  // A sparse 1 GiB file: refused by its size, not read.
  const std::string huge = dir + "/huge.yaml";
  { std::ofstream(huge) << "a: 1\n"; }
  ASSERT_EQ(truncate(huge.c_str(), 1L << 30), 0);
  EXPECT_TRUE(Contains(load_error(huge), "is 1024 MiB")) << load_error(huge);
  EXPECT_TRUE(Contains(load_error(dir + "/none.yaml"), "no such file"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(ConfigLimitsTest, ReadInputFileReadsARegularFileWhole) {
  const std::string dir = MakeTempDir("config_limits_read");
  const std::string text = "a: 1\n" + std::string(100000, '#') + "\n";
  WriteText(dir + "/f.yaml", text);
  EXPECT_EQ(ReadInputFile(dir + "/f.yaml", "test file"), text);
  EXPECT_THROW(ReadInputFile(dir + "/f.yaml", "test file", 1000), InputError);
}

}  // namespace
}  // namespace heliadapt
