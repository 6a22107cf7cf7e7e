// The contract types of talus_contracts (talus-idl-cpp, no DDS) against the IDL and the wire:
// what their generated serialization writes, talus_trialfile's own IDL-driven decoder reads back
// as exactly what their field walk says the sample holds; the walk turns that JSON into the same
// sample again; and a sample survives talus-export's CSV layout through TableReader. Each of the
// three codes (fastcdr statements, field walk, IDL decoder) is checked against the other two.
#include <gtest/gtest.h>

#include <sstream>

#include "contract_samples.hpp"
#include "talus/mcap/cdr.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/idl.hpp"
#include "talus/mcap/table.hpp"
#include "talus/mcap/table_reader.hpp"
#include "talus/trialfile/recording_source.hpp"
#include "talus/wire.hpp"

using namespace talus;
using nlohmann::json;

namespace {

template <typename T>
class ContractTypes : public ::testing::Test {};
using All = ::testing::Types<msg::SensorSample, msg::ActuatorCommand, msg::ControllerState, msg::SafetyStatus,
                             msg::SafetyEvent, msg::OperatorRequest, msg::OperatorResponse, msg::Heartbeat>;
TYPED_TEST_SUITE(ContractTypes, All);

template <typename T>
const mcap::idl::Type& schema_of(mcap::idl::Schema& keep) {
  const auto* cs = mcap::contracts::find(T::kTypeName);
  EXPECT_NE(cs, nullptr) << T::kTypeName;
  keep = mcap::idl::Schema::parse(cs->idl, T::kTypeName);
  return keep.root(T::kTypeName);
}

}  // namespace

TYPED_TEST(ContractTypes, WireBytesDecodeToWhatTheFieldWalkHolds) {
  mcap::idl::Schema keep;
  const auto& type = schema_of<TypeParam>(keep);
  typename TypeSupportOf<TypeParam>::type ts;
  EXPECT_EQ(wire::type_name<TypeParam>(), TypeParam::kTypeName);
  for (uint64_t n : {0ull, 1ull, 7ull, 123ull}) {
    TypeParam m;
    if (n) talus::testing::fill(m, n);
    const auto bytes = wire::serialize(m);
    EXPECT_EQ(bytes.size(), ts.getSerializedSizeProvider(&m)()) << "n = " << n;
    EXPECT_LE(bytes.size(), ts.m_typeSize) << "n = " << n;
    mcap::cdr::DecodeOptions o;
    o.enums_as_names = false;
    o.require_full = true;
    const json decoded = mcap::cdr::decode(type, bytes.data(), bytes.size(), o);
    EXPECT_EQ(decoded, trialfile::to_json(m)) << "n = " << n;
    TypeParam back;
    trialfile::from_json(decoded, back);
    EXPECT_TRUE(back == m) << "n = " << n;
  }
}

TYPED_TEST(ContractTypes, SurviveTheCsvLayoutOfTalusExport) {
  mcap::idl::Schema keep;
  const auto& type = schema_of<TypeParam>(keep);
  std::vector<TypeParam> sent(3);
  for (std::size_t i = 0; i < sent.size(); ++i) talus::testing::fill(sent[i], 11 * i + 2);
  std::stringstream csv;
  trialfile::write_csv(csv, sent);
  std::string line;
  std::getline(csv, line);
  const mcap::TableReader reader(type, mcap::split_csv_line(line));
  for (const auto& want : sent) {
    ASSERT_TRUE(std::getline(csv, line));
    TypeParam got;
    trialfile::from_json(reader.row(mcap::split_csv_line(line)), got);
    EXPECT_TRUE(got == want) << line;
  }
}

TEST(TableReader, SplitsQuotedCellsAsCsvEscapeWritesThem) {
  EXPECT_EQ(mcap::split_csv_line(R"(a, b ,"c,d","say ""hi""",,  " x " )"),
            (std::vector<std::string>{"a", "b", "c,d", "say \"hi\"", "", " x "}));
  EXPECT_EQ(mcap::split_csv_line(mcap::csv_escape("1,\"2\"")), (std::vector<std::string>{"1,\"2\""}));
}

TEST(TableReader, NamesTheColumnOfEveryProblem) {
  mcap::idl::Schema keep;
  const auto& type = schema_of<msg::SafetyStatus>(keep);
  auto error = [&](const std::vector<std::string>& header, const std::vector<std::string>& cells) -> std::string {
    try {
      mcap::TableReader(type, header).row(cells);
    } catch (const mcap::TableError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error({"state", "state"}, {}), "column 'state' appears twice (columns 1 and 2)");
  EXPECT_NE(error({"limits.nope"}, {}).find("column 1 'limits.nope' is not a SafetyStatus field"), std::string::npos);
  EXPECT_NE(error({"active_trips[16].value"}, {}).find("is not a SafetyStatus field"), std::string::npos)
      << "past the sequence's bound";
  EXPECT_EQ(
      error({"mcap.log_time_ns", "state"}, {"x", "SAFETY_STATE_NOPE"}),
      "column 2 (state): 'SAFETY_STATE_NOPE' is neither an enumerator name (SAFETY_STATE_BOOT, ...) nor its number");
  EXPECT_EQ(error({"active_trips.length"}, {"17"}),
            "column 1 (active_trips.length): '17' is not a sequence length (0..16)");
  EXPECT_EQ(error({"sequence_number"}, {"-1"}),
            "column 1 (sequence_number): '-1' is not a uint64 (0..18446744073709551615)");
  const auto m = mcap::TableReader(type, {"active_trips.length", "active_trips[1].value", "armed_by"})
                     .row({"2", "nan", "op, with a comma"});
  ASSERT_EQ(m["active_trips"].size(), 2u);
  EXPECT_EQ(m["active_trips"][0]["value"], 0.0) << "an element the table leaves out is zero";
  EXPECT_EQ(m["active_trips"][1]["value"], "nan");
  EXPECT_EQ(m["armed_by"], "op, with a comma");
  EXPECT_EQ(m["state"], 0u) << "a member without a column keeps its zero value";
}
