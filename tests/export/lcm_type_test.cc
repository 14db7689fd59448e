// The .lcm parser on every shipped type and on the grammar's corners, and the fingerprints
// against lcm-gen's generated getHash(): every hilrig type, and test types with nested,
// multi-dimensional and recursive members (tests/export/lcm/export_test_types.lcm).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "all_types.h"
#include "export/embedded_types.h"
#include "export/lcm_type.h"
#include "export/type_set.h"
#include "hilrig_export_test/all_t.hpp"
#include "hilrig_export_test/point_t.hpp"
#include "hilrig_export_test/tree_t.hpp"
#include "test_log.h"

namespace hilrig::exporter {
namespace {

using testing::AllGeneratedTypes;
using ::testing::HasSubstr;
using testing::ReadTextFile;
using ::testing::StartsWith;

const std::string kLcmTypesDir = std::string(HILRIG_SOURCE_DIR) + "/lcmtypes";
const std::string kTestTypesFile =
    std::string(HILRIG_SOURCE_DIR) + "/tests/export/lcm/export_test_types.lcm";

std::vector<std::filesystem::path> ShippedLcmFiles() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(kLcmTypesDir)) {
    if (e.path().extension() == ".lcm") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TypeSet ShippedTypesFromDisk() {
  TypeSet types;
  for (const auto& f : ShippedLcmFiles()) types.Add({f.string(), ReadTextFile(f.string())});
  return types;
}

TEST(LcmParser, ParsesEveryShippedLcmFile) {
  const auto files = ShippedLcmFiles();
  ASSERT_GE(files.size(), 14u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::vector<LcmStruct> dut = ParseLcm(ReadTextFile(f.string()), f.string());
    ASSERT_EQ(dut.size(), 1u);
    EXPECT_EQ(dut[0].package, "hilrig");
    EXPECT_EQ(dut[0].name, f.stem().string());
    ASSERT_GE(dut[0].members.size(), 2u);
    EXPECT_EQ(dut[0].members[0].name, "utime");
    EXPECT_EQ(dut[0].members[0].type_name, "int64_t");
    EXPECT_FALSE(dut[0].comment.empty()) << "the struct's comment";
    for (const LcmMember& m : dut[0].members) {
      EXPECT_TRUE(m.primitive.has_value()) << m.name;  // hilrig types nest nothing (yet)
    }
  }
}

TEST(LcmParser, ReadsMembersDimensionsAndComments) {
  const std::vector<LcmStruct> dut =
      ParseLcm(ReadTextFile(kLcmTypesDir + "/vehicle_state_t.lcm"), "vehicle_state_t.lcm");
  ASSERT_EQ(dut.size(), 1u);
  const LcmStruct& s = dut[0];
  EXPECT_EQ(s.full_name(), "hilrig.vehicle_state_t");
  EXPECT_THAT(s.comment, StartsWith("The vehicle model's state and outputs after one sim frame."));
  // The struct comment keeps its indented lines as lines.
  EXPECT_THAT(s.comment, HasSubstr("\n  world: road-plane frame"));

  const LcmMember* wheel = s.FindMember("wheel_speed_mps");
  ASSERT_NE(wheel, nullptr);
  EXPECT_EQ(wheel->primitive, Primitive::kDouble);
  ASSERT_EQ(wheel->dims.size(), 1u);
  EXPECT_FALSE(wheel->dims[0].variable);
  EXPECT_EQ(wheel->dims[0].fixed, 4);
  // The heading above the group, then the comment on the member's line.
  EXPECT_EQ(wheel->comment,
            "Per wheel, fl, fr, rl, rr. wheel_omega * rolling radius, metres per second");

  const LcmMember* utime = s.FindMember("utime");
  ASSERT_NE(utime, nullptr);
  EXPECT_THAT(utime->comment, StartsWith("Publication time, microseconds since the Unix epoch"));
  const LcmMember* gear = s.FindMember("gear");
  ASSERT_NE(gear, nullptr);
  EXPECT_EQ(gear->primitive, Primitive::kInt8);
  EXPECT_EQ(gear->comment, "Gear engaged: -1 reverse, 0 neutral, 1..n.");
}

TEST(LcmParser, ReadsVariableArraysAndConstants) {
  const std::vector<LcmStruct> frames =
      ParseLcm(ReadTextFile(kLcmTypesDir + "/can_frames_t.lcm"), "can_frames_t.lcm");
  const LcmMember* t_us = frames.at(0).FindMember("t_us");
  ASSERT_NE(t_us, nullptr);
  ASSERT_EQ(t_us->dims.size(), 1u);
  EXPECT_TRUE(t_us->dims[0].variable);
  EXPECT_EQ(t_us->dims[0].size, "n");
  const LcmMember* data = frames.at(0).FindMember("data");
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(data->primitive, Primitive::kByte);
  EXPECT_EQ(data->dims.at(0).size, "n_data");
  ASSERT_EQ(frames.at(0).constants.size(), 4u);
  EXPECT_EQ(frames.at(0).constants[0].name, "EXTENDED");
  EXPECT_EQ(frames.at(0).constants[0].value, "1");
  EXPECT_EQ(frames.at(0).constants[0].comment, "flags: 29-bit identifier");

  const std::vector<LcmStruct> brake =
      ParseLcm(ReadTextFile(kLcmTypesDir + "/ecu_brake_t.lcm"), "ecu_brake_t.lcm");
  ASSERT_EQ(brake.at(0).constants.size(), 4u);
  EXPECT_EQ(brake.at(0).constants[2].name, "FAULT");
  EXPECT_EQ(brake.at(0).constants[2].comment,
            "the ECU reports a fault; pressures must not be used");
}

TEST(LcmParser, ReadsTheTestTypes) {
  const std::vector<LcmStruct> dut = ParseLcm(ReadTextFile(kTestTypesFile), "test.lcm");
  ASSERT_EQ(dut.size(), 3u);
  EXPECT_EQ(dut[0].full_name(), "hilrig_export_test.point_t");
  EXPECT_EQ(dut[0].comment, "A point, in metres.");
  EXPECT_EQ(dut[0].members[1].comment, "metres");  // a /* */ comment after the member
  const LcmStruct& all = dut[1];
  ASSERT_EQ(all.constants.size(), 3u);
  EXPECT_EQ(all.constants[1].name, "L");
  EXPECT_EQ(all.constants[1].value, "-0x10");
  EXPECT_EQ(all.constants[1].comment, "two constants");
  const LcmMember* grid = all.FindMember("grid");
  ASSERT_NE(grid, nullptr);
  ASSERT_EQ(grid->dims.size(), 2u);
  EXPECT_FALSE(grid->dims[0].variable);
  EXPECT_TRUE(grid->dims[1].variable);
  const LcmMember* p = all.FindMember("p");
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->primitive.has_value());
  EXPECT_EQ(p->type_name, "hilrig_export_test.point_t");  // the file's package
  EXPECT_EQ(all.FindMember("fixed_pts")->type_name, "hilrig_export_test.point_t");
  // `boolean flags[2], more_flags[m];`: two members of one declaration.
  ASSERT_NE(all.FindMember("more_flags"), nullptr);
  EXPECT_EQ(all.FindMember("more_flags")->dims.at(0).size, "m");
}

TEST(LcmParser, ReportsErrorsWithTheLine) {
  struct Case {
    const char* text;
    int line;
    const char* message;
  };
  const Case cases[] = {
      {"struct a_t {\n  double v[n];\n}", 2, "unknown variable array index 'n'"},
      {"struct a_t {\n  double n;\n  double v[n];\n}", 3, "must be an integer type"},
      {"struct a_t {\n  int32_t n[2];\n  double v[n];\n}", 3, "must not be an array"},
      {"struct a_t {\n  double x\n}", 3, "expected `;` (got '}')"},
      {"struct a_t {\n  double x;\n  int8_t x;\n}", 3, "duplicate member name 'x'"},
      {"struct a_t {\n  double v[0];\n}", 2, "constant array size must be an integer > 0"},
      {"struct a_t {\n  const int8_t K = 300;\n}", 2, "value out of range for int8_t"},
      {"struct a_t {\n  const string S = x;\n}", 2, "invalid type for const"},
      {"struct a_t {\n  double x;\n", 3, "expected `}`"},
      {"enum e_t { A, B }", 1, "enums are not supported"},
      {"package p;\n\nstruct 1a { }", 3, "invalid struct name '1a'"},
      {"/* never closed\nstruct a_t {}", 1, "unterminated /* comment"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      ParseLcm(c.text, "bad.lcm");
      ADD_FAILURE() << "no error";
    } catch (const LcmParseError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_THAT(e.what(), StartsWith("bad.lcm:" + std::to_string(c.line) + ": "));
      EXPECT_THAT(e.what(), HasSubstr(c.message));
    }
  }
}

TEST(TypeList, CoversEveryShippedLcmFile) {
  std::set<std::string> listed, shipped;
  for (const auto& t : AllGeneratedTypes()) listed.insert(t.name);
  for (const auto& f : ShippedLcmFiles()) shipped.insert("hilrig." + f.stem().string());
  EXPECT_EQ(listed, shipped) << "add the type to tests/export/all_types.h";
}

TEST(Fingerprint, EqualsGetHashForEveryHilrigType) {
  const TypeSet dut = ShippedTypesFromDisk();
  for (const auto& t : AllGeneratedTypes()) {
    SCOPED_TRACE(t.name);
    const LcmStruct* s = dut.Find(t.name);
    ASSERT_NE(s, nullptr) << "not parsed from lcmtypes/";
    EXPECT_EQ(dut.Fingerprint(*s), t.hash) << std::hex << dut.Fingerprint(*s) << " vs " << t.hash;
  }
}

TEST(Fingerprint, EqualsGetHashForNestedMultiDimensionalAndRecursiveTypes) {
  TypeSet dut;
  dut.Add({kTestTypesFile, ReadTextFile(kTestTypesFile)});
  const std::map<std::string, std::uint64_t> expected = {
      {"hilrig_export_test.point_t",
       static_cast<std::uint64_t>(hilrig_export_test::point_t::getHash())},
      {"hilrig_export_test.all_t",
       static_cast<std::uint64_t>(hilrig_export_test::all_t::getHash())},
      {"hilrig_export_test.tree_t",
       static_cast<std::uint64_t>(hilrig_export_test::tree_t::getHash())},
  };
  for (const auto& [name, hash] : expected) {
    SCOPED_TRACE(name);
    const LcmStruct* s = dut.Find(name);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(dut.Fingerprint(*s), hash);
  }
}

TEST(Fingerprint, IgnoresCommentsConstantsAndTheStructName) {
  const std::vector<LcmStruct> a =
      ParseLcm("package p; struct a_t { const int8_t K = 1; double x; // c\n int32_t v[2]; }", "a");
  const std::vector<LcmStruct> b =
      ParseLcm("package q;\n/* other */ struct b_t {\n double x;\n int32_t v[2];\n}", "b");
  EXPECT_EQ(BaseHash(a.at(0)), BaseHash(b.at(0)));
  const std::vector<LcmStruct> c = ParseLcm("struct a_t { double y; int32_t v[2]; }", "c");
  EXPECT_NE(BaseHash(a.at(0)), BaseHash(c.at(0)));
}

TEST(Fingerprint, NamesAMissingNestedType) {
  TypeSet dut;
  dut.Add({"x.lcm", "package p; struct a_t { other_t o; }"});
  try {
    dut.Fingerprint(*dut.Find("p.a_t"));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.a_t.o: type p.other_t is not among the known types"));
  }
}

TEST(EmbeddedTypes, AreTheShippedLcmFiles) {
  const auto files = ShippedLcmFiles();
  const std::vector<TypeSource>& dut = EmbeddedTypeSources();
  ASSERT_EQ(dut.size(), files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(dut[i].origin, "lcmtypes/" + files[i].filename().string() + " (built in)");
    EXPECT_EQ(dut[i].text, ReadTextFile(files[i].string())) << files[i];
  }
  const TypeSet builtin = BuiltInTypes();
  for (const auto& t : AllGeneratedTypes()) {
    const LcmStruct* s = builtin.Find(t.name);
    ASSERT_NE(s, nullptr) << t.name;
    EXPECT_EQ(builtin.Fingerprint(*s), t.hash) << t.name;
  }
}

TEST(TypeSet, RefusesADuplicateType) {
  TypeSet dut;
  dut.Add({"one.lcm", "package p; struct a_t { double x; }"});
  try {
    dut.Add({"two.lcm", "package p;\nstruct a_t { double y; }"});
    ADD_FAILURE() << "no error";
  } catch (const LcmParseError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("two.lcm:2: duplicate type p.a_t (already declared in one.lcm)"));
  }
}

}  // namespace
}  // namespace hilrig::exporter
