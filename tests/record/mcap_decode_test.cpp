// talus_trialfile's IDL parser and CDR decoder against the generated types: every field of every
// contract decodes to what contract_samples.cpp filled in; bad schemas and payloads give
// errors that say what and where.
#include <gtest/gtest.h>

#include "contract_samples.hpp"
#include "error_of.hpp"
#include "expected_json.hpp"
#include "talus/mcap/cdr.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/idl.hpp"
#include "talus/mcap/table.hpp"
#include "talus/wire.hpp"

using namespace talus;
using namespace talus::mcap;
using nlohmann::json;

namespace {

// Expected JSON writes 64-bit integers as strings.
std::string mismatch(const json& got, const json& want, const std::string& path) {
  if (want.is_string() && got.is_number_integer()) {
    const std::string g =
        got.is_number_unsigned() ? std::to_string(got.get<uint64_t>()) : std::to_string(got.get<int64_t>());
    return g == want.get<std::string>() ? "" : path + ": " + g + " vs " + want.dump();
  }
  if (want.is_object()) {
    if (!got.is_object() || got.size() != want.size()) return path + ": member sets differ";
    for (const auto& [k, v] : want.items()) {
      if (!got.contains(k)) return path + "." + k + ": missing";
      const auto m = mismatch(got.at(k), v, path + "." + k);
      if (!m.empty()) return m;
    }
    return "";
  }
  if (want.is_array()) {
    if (!got.is_array() || got.size() != want.size()) return path + ": lengths differ";
    for (std::size_t i = 0; i < want.size(); ++i) {
      const auto m = mismatch(got.at(i), want.at(i), path + "[" + std::to_string(i) + "]");
      if (!m.empty()) return m;
    }
    return "";
  }
  return got == want ? "" : path + ": " + got.dump() + " vs " + want.dump();
}

template <typename T>
void check_contract(uint64_t n) {
  const std::string type = talus::wire::type_name<T>();
  const auto* cs = contracts::find(type);
  ASSERT_NE(cs, nullptr) << type;
  const idl::Schema schema = idl::Schema::parse(cs->idl, type);
  T m;
  talus::testing::fill(m, n);
  const auto bytes = talus::wire::serialize(m);
  cdr::DecodeOptions o;
  o.enums_as_names = false;
  o.require_full = true;
  const json got = cdr::decode(schema.root(type), bytes.data(), bytes.size(), o);
  EXPECT_EQ(mismatch(got, talus::testing::expected_json(type, n), type), "");
}

using talus::testing::error_of;

}  // namespace

TEST(ContractSchemas, AreSelfContainedAndNamedByScope) {
  for (const auto& type : talus::testing::contract_type_names()) {
    const auto* cs = contracts::find(type);
    ASSERT_NE(cs, nullptr) << type;
    EXPECT_EQ(cs->idl.find("#include"), std::string::npos) << type;
    EXPECT_NE(cs->idl.find("enum DeviceId"), std::string::npos) << type << ": Common.idl inlined";
    const idl::Schema s = idl::Schema::parse(cs->idl, type);
    EXPECT_NO_THROW(s.root(type));
  }
}

TEST(CdrDecoder, EveryFieldOfEveryContractMatchesTheGeneratedTypes) {
  for (uint64_t n : {1u, 2u, 77u, 100000u}) {
    check_contract<msg::SensorSample>(n);
    check_contract<msg::ActuatorCommand>(n);
    check_contract<msg::ControllerState>(n);
    check_contract<msg::SafetyStatus>(n);
    check_contract<msg::SafetyEvent>(n);
    check_contract<msg::OperatorRequest>(n);
    check_contract<msg::OperatorResponse>(n);
    check_contract<msg::Heartbeat>(n);
  }
}

TEST(CdrDecoder, BigEndianAndXcdr2PlainAreDecodedToo) {
  const std::string text = "module m { struct S { uint8 a; double d; uint16 b; string s; sequence<int32> q; }; };";
  const auto schema = idl::Schema::parse(text, "t");
  // XCDR1 big endian: double aligned to 8 after the header.
  const std::vector<uint8_t> be = {0x00, 0x00, 0, 0, 7, 0, 0,    0,    0,    0,    0,    0,   0x3f, 0xf0,
                                   0,    0,    0, 0, 0, 0, 0x00, 0x05, 0,    0,    0,    0,   0,    3,
                                   'h',  'i',  0, 0, 0, 0, 0,    1,    0xff, 0xff, 0xff, 0xfe};
  const json j = cdr::decode(schema.root("m::S"), be.data(), be.size());
  EXPECT_EQ(j["a"], 7);
  EXPECT_EQ(j["d"], 1.0);
  EXPECT_EQ(j["b"], 5);
  EXPECT_EQ(j["s"], "hi");
  EXPECT_EQ(j["q"], json::array({-2}));
  // XCDR2 (CDR2_LE): 8-byte values align to 4 only.
  const std::vector<uint8_t> x2 = {0x00, 0x07, 0, 0, 7, 0, 0, 0, 0,   0,   0, 0, 0, 0, 0xf0, 0x3f,
                                   5,    0,    0, 0, 3, 0, 0, 0, 'h', 'i', 0, 0, 0, 0, 0,    0};
  const json k = cdr::decode(schema.root("m::S"), x2.data(), x2.size());
  EXPECT_EQ(k["d"], 1.0);
  EXPECT_EQ(k["s"], "hi");
  EXPECT_EQ(k["q"], json::array());
}

TEST(CdrDecoder, BadPayloadsNameTheFieldAndOffset) {
  const auto* cs = contracts::find("talus::msg::SafetyStatus");
  const auto schema = idl::Schema::parse(cs->idl, "s");
  msg::SafetyStatus m;
  talus::testing::fill(m, 3);
  auto b = talus::wire::serialize(m);
  const auto& root = schema.root("talus::msg::SafetyStatus");
  const auto truncated = std::vector<uint8_t>(b.begin(), b.begin() + 100);
  EXPECT_NE(error_of([&] { cdr::decode(root, truncated.data(), truncated.size()); }).find("truncated payload"),
            std::string::npos);
  auto bad_enum = b;
  bad_enum[4 + 16] = 99;  // state, after sequence_number and publish_time_ns
  EXPECT_NE(error_of([&] {
              cdr::decode(root, bad_enum.data(), bad_enum.size());
            }).find("talus::msg::SafetyStatus.state (byte 24): value 99 is not an enumerator"),
            std::string::npos)
      << error_of([&] { cdr::decode(root, bad_enum.data(), bad_enum.size()); });
  auto pl = b;
  pl[1] = 0x03;
  EXPECT_NE(error_of([&] { cdr::decode(root, pl.data(), pl.size()); }).find("PL_CDR_LE is not supported"),
            std::string::npos);
  // The typed path refuses the same bytes with a reason, never a crash.
  msg::SafetyStatus out;
  EXPECT_THROW(talus::wire::deserialize(truncated.data(), truncated.size(), out), talus::wire::DecodeError);
}

TEST(IdlParser, WrongSchemasGiveLineAndColumn) {
  EXPECT_NE(error_of([] {
              idl::Schema::parse("#include \"Common.idl\"\nstruct A { uint8 x; };", "s.idl");
            }).find("s.idl:1:1: preprocessor directive"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              idl::Schema::parse("module m {\n struct A { Foo x; };\n};", "s.idl");
            }).find("s.idl:2:17: unknown type 'Foo'"),
            std::string::npos)
      << error_of([] { idl::Schema::parse("module m {\n struct A { Foo x; };\n};", "s.idl"); });
  EXPECT_NE(
      error_of([] { idl::Schema::parse("union U switch (long) { case 1: long a; };", "u"); }).find("not supported"),
      std::string::npos);
  const auto s = idl::Schema::parse("module m { struct A { uint8 x; }; };", "s");
  EXPECT_NE(error_of([&] { s.root("m::B"); }).find("does not define 'm::B'"), std::string::npos);
  EXPECT_NE(error_of([] { idl::Schema::parse("struct A { uint8 x; uint8 x; };", "d"); }).find("appears twice"),
            std::string::npos);
}

TEST(IdlParser, SupportsTypedefsConstsArraysAndScopes) {
  const auto s = idl::Schema::parse(R"(
    module a { const long N = 3; typedef double Vec[N]; enum E { X, @value(5) Y };
      module b { struct In { E e; }; };
      struct Out { a::b::In in; Vec v; sequence<b::In, N> many; unsigned long long big; string<8> name; }; };)",
                                    "t");
  const auto& out = s.root("::a::Out");
  ASSERT_EQ(out.fields.size(), 5u);
  EXPECT_EQ(out.fields[1].type->kind, idl::Kind::Array);
  EXPECT_EQ(out.fields[1].type->bound, 3u);
  EXPECT_EQ(out.fields[2].type->bound, 3u);
  EXPECT_EQ(out.fields[3].type->kind, idl::Kind::UInt64);
  EXPECT_STREQ(out.fields[0].type->fields[0].type->enumerator_name(5), "Y");
}

TEST(TableLayout, FlattensWithDottedNamesUnitsAndBoundedSequences) {
  const auto* cs = contracts::find("talus::msg::SafetyStatus");
  const auto schema = idl::Schema::parse(cs->idl, "s");
  TableLayout t(schema.root("talus::msg::SafetyStatus"));
  const auto& cols = t.columns();
  auto col = [&](const std::string& n) {
    for (const auto& c : cols) {
      if (c.name == n) return c;
    }
    return TableColumn{"(missing) " + n, "", ""};
  };
  EXPECT_EQ(col("limits.ankle_angle_min_rad").unit, "rad");
  EXPECT_EQ(col("limits.ankle_velocity_max_radps").unit, "rad/s");
  EXPECT_EQ(col("publish_time_ns").type, "int64");
  EXPECT_EQ(col("active_trips.length").type, "uint32");
  EXPECT_EQ(col("latched_trips[15].detail").type, "string");
  EXPECT_EQ(col("evaluated_sample_sequence_number[1]").type, "uint64");
  msg::SafetyStatus m;
  talus::testing::fill(m, 9);
  const auto b = talus::wire::serialize(m);
  std::vector<std::string> cells;
  t.row(cdr::decode(schema.root("talus::msg::SafetyStatus"), b.data(), b.size()), cells);
  ASSERT_EQ(cells.size(), cols.size());
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].name == "active_trips.length") {
      EXPECT_EQ(cells[i], "3");
    }
    if (cols[i].name == "active_trips[3].detail") {
      EXPECT_EQ(cells[i], "");  // past the length
    }
    if (cols[i].name == "state") {
      EXPECT_EQ(cells[i], "SAFETY_STATE_TRIPPED");
    }
    if (cols[i].name == "limits.ankle_angle_min_rad") {
      EXPECT_EQ(std::stod(cells[i]), m.limits().ankle_angle_min_rad());
    }
  }
}
