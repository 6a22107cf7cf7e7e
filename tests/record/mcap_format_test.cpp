// talus_trialfile: what it writes is the MCAP the spec describes, what it reads it checks, and
// damaged files give clear errors (never a crash) while every complete chunk stays readable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>

#include "contract_samples.hpp"
#include "error_of.hpp"
#include "mcap_test_files.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/crc32.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

using namespace talus;
using namespace talus::mcap;
using talus::testing::contract_file;

namespace {

std::string temp_path(const std::string& name) {
  return "/tmp/talus-mcap-test-" + std::to_string(getpid()) + "-" + name;
}

void write_file(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

uint64_t count_messages(McapReader& r) {
  auto c = r.messages();
  MessageView m;
  uint64_t n = 0;
  while (c.next(m)) ++n;
  return n;
}

using talus::testing::error_of;

// Offsets of the chunk records, in file order, from the summary.
std::vector<ChunkIndex> chunks_of(const std::vector<uint8_t>& b) {
  McapReader r(b, "mem");
  return r.chunk_indexes();
}

}  // namespace

TEST(Crc32, MatchesTheStandardCheckValue) {
  // CRC-32/ISO-HDLC check value of "123456789".
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  uint32_t s = crc32_init();
  s = crc32_update(s, "12345", 5);
  s = crc32_update(s, "6789", 4);
  EXPECT_EQ(crc32_final(s), 0xCBF43926u);
}

TEST(McapWriter, EmptyFileIsHeaderDataEndSummaryFooter) {
  std::vector<uint8_t> b;
  {
    McapWriter w(std::make_unique<MemorySink>(b), WriterOptions{});
    w.close();
  }
  ASSERT_GE(b.size(), 16u);
  EXPECT_EQ(std::memcmp(b.data(), kMagic, 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, kMagic, 8), 0);
  EXPECT_EQ(b[8], static_cast<uint8_t>(Op::Header));
  McapReader r(b, "mem");
  EXPECT_TRUE(r.has_summary());
  ASSERT_TRUE(r.statistics());
  EXPECT_EQ(r.statistics()->message_count, 0u);
  EXPECT_TRUE(validate(r).empty());
}

TEST(McapWriter, EveryCompressionRoundTripsAndValidates) {
  for (auto c : {Compression::None, Compression::Lz4, Compression::Zstd}) {
    SCOPED_TRACE(compression_name(c));
    const auto f = contract_file(c, 60);
    McapReader r(f.bytes, "mem");
    const auto problems = validate(r);
    EXPECT_TRUE(problems.empty()) << problems.front();
    EXPECT_EQ(r.statistics()->message_count, f.messages);
    EXPECT_GT(r.chunk_indexes().size(), 3u);
    for (const auto& ci : r.chunk_indexes()) EXPECT_EQ(ci.compression, compression_name(c));
    EXPECT_EQ(r.channels().size(), 8u);
    ASSERT_EQ(r.schemas().size(), 8u);
    for (const auto& [id, s] : r.schemas()) {
      EXPECT_EQ(s.encoding, "omgidl");
      EXPECT_EQ(s.data.find('#'), std::string::npos) << s.name;
    }
    // Field by field through the generated types.
    auto cur = r.messages({topics::safety_status().name});
    MessageView m;
    uint64_t n = 0;
    while (cur.next(m)) {
      msg::SafetyStatus got, want;
      talus::wire::decode(m, got);
      talus::testing::fill(want, ++n);
      EXPECT_TRUE(got == want) << "SafetyStatus " << n;
    }
    EXPECT_EQ(n, 60u);
    const auto md = r.metadata();
    ASSERT_EQ(md.size(), 2u);
    EXPECT_EQ(md[0].name, "trial");
    EXPECT_EQ(md[0].metadata.at("subject_id"), "S-test");
  }
}

TEST(McapWriter, BackgroundIoWritesTheSameFile) {
  std::vector<uint8_t> a, b;
  for (bool bg : {false, true}) {
    WriterOptions o;
    o.background = bg;
    o.chunk_size = 1000;
    McapWriter w(std::make_unique<MemorySink>(bg ? b : a), o);
    const uint16_t s = w.add_schema("x", "omgidl", "struct x { uint8 v; };");
    const uint16_t c = w.add_channel(s, "t", "cdr");
    for (int i = 0; i < 500; ++i) {
      const uint8_t p[5] = {0, 1, 0, 0, static_cast<uint8_t>(i)};
      w.write(c, i, 1000 + i, 999 + i, p, 5);
    }
    w.close();
  }
  EXPECT_EQ(a, b);
}

TEST(McapReader, WrongMagicIsAClearError) {
  auto f = contract_file(Compression::Zstd, 5);
  f.bytes[1] = 'X';
  const std::string e = error_of([&] { McapReader r(f.bytes, "x.mcap"); });
  EXPECT_NE(e.find("x.mcap: not an MCAP file: wrong magic at file offset 0"), std::string::npos) << e;
  EXPECT_NE(error_of([] {
              McapReader r(std::vector<uint8_t>{1, 2, 3}, "tiny");
            }).find("not an MCAP file"),
            std::string::npos);
  EXPECT_NE(error_of([] { McapReader r("/nonexistent/a.mcap"); }).find("cannot open /nonexistent/a.mcap"),
            std::string::npos);
}

TEST(McapReader, CorruptChunkCrcNamesTheChunk) {
  auto f = contract_file(Compression::None, 40);
  const auto chunks = chunks_of(f.bytes);
  ASSERT_GT(chunks.size(), 2u);
  const auto& bad = chunks[1];
  // A byte in the middle of the chunk's records (not its header).
  f.bytes[bad.chunk_start_offset + bad.chunk_length - 20] ^= 0x40;
  McapReader r(f.bytes, "bad.mcap");  // the summary is intact
  const std::string e = error_of([&] { count_messages(r); });
  EXPECT_NE(e.find("Chunk at file offset " + std::to_string(bad.chunk_start_offset) + ": CRC mismatch"),
            std::string::npos)
      << e;
  // A tolerant reader skips exactly that chunk.
  ReadOptions ro;
  ro.skip_bad_chunks = true;
  McapReader t(f.bytes, "bad.mcap", ro);
  auto c = t.messages();
  MessageView m;
  uint64_t n = 0;
  while (c.next(m)) ++n;
  EXPECT_EQ(c.report().chunks_skipped, 1u);
  EXPECT_LT(n, f.messages);
  EXPECT_GT(n, 0u);
}

TEST(McapReader, CorruptSummaryCrcIsDetected) {
  auto f = contract_file(Compression::Zstd, 10);
  McapReader ok(f.bytes, "mem");
  f.bytes[ok.footer()->summary_start + 30] ^= 1;
  const std::string e = error_of([&] { McapReader r(f.bytes, "s.mcap"); });
  EXPECT_NE(e.find("summary CRC mismatch"), std::string::npos) << e;
}

TEST(McapReader, CorruptDataSectionIsDetectedByItsCrc) {
  auto f = contract_file(Compression::None, 10);
  // The Header's library string: not covered by any chunk CRC, only by the data section CRC.
  f.bytes[8 + 9 + 4 + 4 + 2] ^= 1;
  McapReader r(f.bytes, "d.mcap");
  const std::string e = error_of([&] { count_messages(r); });
  EXPECT_NE(e.find("data section CRC mismatch"), std::string::npos) << e;
}

TEST(McapReader, TruncatedFileNeedsAllowTruncatedAndKeepsEveryCompleteChunk) {
  const auto f = contract_file(Compression::Zstd, 80, 2048);
  const auto chunks = chunks_of(f.bytes);
  ASSERT_GT(chunks.size(), 10u);
  // Messages in each chunk, in file order.
  std::vector<uint64_t> per_chunk;
  {
    McapReader r(f.bytes, "mem");
    auto c = r.messages();
    c.on_record = [&](uint8_t op, uint64_t, uint64_t, bool in_chunk, const uint8_t*) {
      if (!in_chunk && op == static_cast<uint8_t>(Op::Chunk)) per_chunk.push_back(0);
      if (in_chunk && op == static_cast<uint8_t>(Op::Message)) ++per_chunk.back();
    };
    MessageView m;
    while (c.next(m)) {
    }
  }
  ASSERT_EQ(per_chunk.size(), chunks.size());
  for (uint64_t cut : {uint64_t{9}, uint64_t{30}, chunks[0].chunk_start_offset + 5, chunks[3].chunk_start_offset + 1,
                       chunks[3].chunk_start_offset + chunks[3].chunk_length - 1, chunks[7].chunk_start_offset,
                       static_cast<uint64_t>(f.bytes.size() - 1), static_cast<uint64_t>(f.bytes.size() - 30)}) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    std::vector<uint8_t> t(f.bytes.begin(), f.bytes.begin() + static_cast<long>(cut));
    const std::string e = error_of([&] { McapReader r(t, "cut.mcap"); });
    EXPECT_TRUE(e.find("incomplete MCAP file") != std::string::npos || e.find("truncated") != std::string::npos) << e;
    if (cut < 64) continue;  // not even a whole Header
    ReadOptions ro;
    ro.allow_truncated = true;
    McapReader r(t, "cut.mcap", ro);
    uint64_t want = 0;
    for (std::size_t k = 0; k < chunks.size(); ++k) {
      if (chunks[k].chunk_start_offset + chunks[k].chunk_length <= cut) want += per_chunk[k];
    }
    if (cut >= f.bytes.size() - 30) want = f.messages;  // only the summary/footer is gone
    EXPECT_EQ(count_messages(r), want);
  }
}

TEST(McapRecover, RewritesATruncatedFileCompleteAndIndexed) {
  const auto f = contract_file(Compression::Lz4, 80, 2048);
  const auto chunks = chunks_of(f.bytes);
  const uint64_t cut = chunks[5].chunk_start_offset + chunks[5].chunk_length / 2;
  const std::string in = temp_path("cut.mcap"), out = temp_path("recovered.mcap");
  write_file(in, std::vector<uint8_t>(f.bytes.begin(), f.bytes.begin() + static_cast<long>(cut)));
  unlink(out.c_str());
  const auto rep = recover(in, out);
  EXPECT_FALSE(rep.source_was_complete);
  EXPECT_EQ(rep.chunks, 5u);
  McapReader r(out);
  EXPECT_TRUE(validate(r).empty());
  EXPECT_EQ(r.statistics()->message_count, rep.messages);
  bool noted = false, trial = false;
  for (const auto& m : r.metadata()) {
    noted = noted || (m.name == "recovery" && m.metadata.at("source_complete") == "false");
    trial = trial || m.name == "trial";
  }
  EXPECT_TRUE(noted);
  EXPECT_TRUE(trial);
  // What was recovered is intact.
  auto c = r.messages({topics::sensor_sample(msg::DEVICE_LEFT).name});
  MessageView m;
  uint64_t n = 0;
  while (c.next(m)) {
    msg::SensorSample got, want;
    talus::wire::decode(m, got);
    talus::testing::fill(want, ++n);
    EXPECT_TRUE(got == want);
  }
  EXPECT_GE(n, 3u);
  unlink(in.c_str());
  unlink(out.c_str());
}

TEST(McapWriter, NeverOverwritesAndNamesTheFailure) {
  const std::string p = temp_path("exists.mcap");
  write_file(p, {1, 2, 3});
  const std::string e = error_of([&] { FileSink s(p); });
  EXPECT_NE(e.find("the file exists"), std::string::npos) << e;
  unlink(p.c_str());
  const std::string full = error_of([] { McapWriter w(std::make_unique<FileSink>("/dev/full"), WriterOptions{}); });
  EXPECT_NE(full.find("cannot write /dev/full: No space left on device (ENOSPC)"), std::string::npos) << full;
}

TEST(McapWriter, BackgroundWriteFailureSurfacesOnTheNextCall) {
  WriterOptions o;
  o.background = true;
  o.chunk_size = 256;
  // /dev/full accepts the open; the header write fails at once.
  EXPECT_THROW(McapWriter(std::make_unique<FileSink>("/dev/full"), o), IoError);
}
