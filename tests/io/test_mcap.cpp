// The MCAP writer and reader: known answers (CRC-32, the file's layout), round trips with and
// without compression, and damaged files refused with the byte offset, never a crash.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "eaae/core/error.hpp"
#include "eaae/io/mcap.hpp"

namespace eaae::io::mcap {
namespace {

std::uint64_t U64At(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k) {
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[at + k])) << (8 * k);
  }
  return v;
}

// Two channels on one schema, 40 messages, chunks of about 300 bytes (so several).
WriterOptions Options(Compression c, std::size_t chunk_bytes = 1 << 20) {
  WriterOptions o;
  o.compression = c;
  o.chunk_bytes = chunk_bytes;
  return o;
}

std::string Sample(Compression c, std::size_t chunk_bytes = 300) {
  Writer w(Options(c, chunk_bytes));
  const std::uint16_t s = w.AddSchema("test.Number", "jsonschema", R"({"type":"object"})");
  const std::uint16_t a = w.AddChannel(s, "/a", "json", {{"k", "v"}});
  const std::uint16_t b = w.AddChannel(s, "/b", "json");
  w.AddMetadata({"eaae", {{"epoch_ns", "0"}}});
  for (int i = 0; i < 40; ++i) {
    w.Write(i % 3 == 0 ? b : a, 100000000ull * static_cast<std::uint64_t>(i),
            "{\"v\":" + std::to_string(i) + "}");
  }
  return w.Finish();
}

TEST(Mcap, Crc32KnownAnswer) {
  // The CRC-32 check value (ISO-HDLC) of "123456789".
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  // Continued in two parts, the same.
  EXPECT_EQ(Crc32("6789", 4, Crc32("12345", 5)), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
}

TEST(Mcap, LayoutIsTheSpecifications) {
  const std::string b = Sample(Compression::kNone);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(b.size(), 16u + 29u);
  EXPECT_EQ(b.substr(0, 8), magic);
  EXPECT_EQ(b.substr(b.size() - 8), magic);
  EXPECT_EQ(b[8], '\x01');  // the header first
  // The footer: opcode 2, 20 bytes, then the summary's start, right after Data End (0x0f).
  const std::size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], '\x02');
  EXPECT_EQ(U64At(b, footer + 1), 20u);
  const std::uint64_t summary = U64At(b, footer + 9);
  EXPECT_EQ(b[summary - 13], '\x0f');
  const std::uint64_t offsets = U64At(b, footer + 17);
  EXPECT_GT(offsets, summary);
  EXPECT_EQ(b[offsets], '\x0e');  // a summary offset record
}

TEST(Mcap, RoundTripsWithAndWithoutCompression) {
  std::vector<Compression> kinds{Compression::kNone};
  if (ZstdAvailable()) kinds.push_back(Compression::kZstd);
  for (const Compression c : kinds) {
    const File f = Read(Sample(c), "sample.mcap");
    EXPECT_GT(f.chunks, 2u);
    EXPECT_TRUE(f.has_summary);
    ASSERT_EQ(f.schemas.size(), 1u);
    EXPECT_EQ(f.schemas.at(1).name, "test.Number");
    ASSERT_EQ(f.channels.size(), 2u);
    ASSERT_NE(f.FindTopic("/a"), nullptr);
    EXPECT_EQ(f.FindTopic("/a")->metadata.at("k"), "v");
    ASSERT_EQ(f.messages.size(), 40u);
    std::uint32_t seq_a = 0, seq_b = 0;
    for (std::size_t i = 0; i < 40; ++i) {
      const Message& m = f.messages[i];
      EXPECT_EQ(m.log_time_ns, 100000000ull * i);
      EXPECT_EQ(m.data, "{\"v\":" + std::to_string(i) + "}");
      const bool on_b = f.channels.at(m.channel_id).topic == "/b";
      EXPECT_EQ(on_b, i % 3 == 0);
      EXPECT_EQ(m.sequence, on_b ? seq_b++ : seq_a++);
    }
    ASSERT_EQ(f.metadata.size(), 1u);
    EXPECT_EQ(f.metadata[0].entries.at("epoch_ns"), "0");
  }
}

TEST(Mcap, ZstdChunksAreSmaller) {
  if (!ZstdAvailable()) GTEST_SKIP() << "this build has no libzstd";
  Writer plain(Options(Compression::kNone)), zstd(Options(Compression::kZstd));
  for (Writer* w : {&plain, &zstd}) {
    const std::uint16_t ch = w->AddChannel(0, "/x", "json");
    for (int i = 0; i < 2000; ++i) {
      w->Write(ch, static_cast<std::uint64_t>(i),
               "{\"timestamp\":{\"sec\":12,\"nsec\":300000000},\"power_w\":123.456,"
               "\"energy_j\":4567.891}");
    }
  }
  // The chunks shrink; the message indexes (16 bytes a message) stay as they are.
  const std::string p = plain.Finish(), z = zstd.Finish();
  EXPECT_LT(z.size() * 4, p.size());
  EXPECT_EQ(Read(z, "z.mcap").messages.size(), 2000u);
}

// Every prefix of a file is refused with "FILE: byte N: ...", N within the file.
TEST(Mcap, EveryTruncationIsRefusedNamingFileAndByte) {
  const std::string b = Sample(ZstdAvailable() ? Compression::kZstd : Compression::kNone);
  for (std::size_t n = 0; n < b.size(); ++n) {
    try {
      (void)Read(b.substr(0, n), "cut.mcap");
      ADD_FAILURE() << "a file cut to " << n << " bytes was read";
    } catch (const InputError& e) {
      const std::string what = e.what();
      ASSERT_EQ(what.rfind("cut.mcap: byte ", 0), 0u) << what;
      const std::uint64_t at = std::stoull(what.substr(15));
      EXPECT_LE(at, n) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos);
    }
  }
}

TEST(Mcap, ADamagedChunkFailsItsCrcAtItsOffset) {
  std::string b = Sample(Compression::kNone, 1 << 20);  // one chunk
  // The first chunk: walk the records from the header.
  std::size_t chunk = 8;
  while (b[chunk] != '\x06') chunk += 9 + U64At(b, chunk + 1);
  b[chunk + 9 + 8 + 8 + 8 + 4 + 4 + 8 + 100] ^= 0x20;  // a byte of its records
  try {
    (void)Read(b, "bad.mcap");
    FAIL() << "a damaged chunk was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.mcap: byte " + std::to_string(chunk) + ": chunk"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

TEST(Mcap, ADamagedSummaryOrDataSectionFailsItsCrc) {
  const std::string good = Sample(Compression::kNone);
  const std::size_t footer = good.size() - 8 - 29;
  const std::uint64_t summary = U64At(good, footer + 9);
  std::string b = good;
  b[summary + 20] ^= 0x01;  // inside the summary's first record
  EXPECT_THROW((void)Read(b, "s.mcap"), InputError);
  b = good;
  b[8 + 9 + 2] ^= 0x01;  // the header's profile length: breaks the header or the data CRC
  EXPECT_THROW((void)Read(b, "d.mcap"), InputError);
  b = good;
  b.back() = 'X';  // the closing magic
  try {
    (void)Read(b, "m.mcap");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("closing magic"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)Read("not an mcap file at all", "t.mcap"), InputError);
}

TEST(Mcap, ZstdRefusedWithoutLibzstd) {
  if (ZstdAvailable()) {
    EXPECT_EQ(DefaultCompression(), Compression::kZstd);
  } else {
    EXPECT_THROW(Writer(Options(Compression::kZstd)), ParameterError);
  }
}

}  // namespace
}  // namespace eaae::io::mcap
