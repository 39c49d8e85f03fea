// Packing files: exact round trip of every double, and one test per kind of
// malformed file, each asserting the message names the problem and its line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "core/io/packing_io.h"
#include "support/error_message.h"
#include "support/test_util.h"

namespace {

using namespace silo;
using silo::io::format_packing;
using silo::io::parse_packing;
using silo::test::error_message;
using testing::HasSubstr;
using testing::StartsWith;

const std::string header = "# silo-packing 1\n# width=10 aperture=0 periodic=0\nid,x,y,r,s1,s2\n";

std::string parse_error(const std::string& text) {
  return error_message([&] { parse_packing(text, "p.csv"); });
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

TEST(PackingRoundTrip, EveryDoubleComesBackBitIdentical) {
  const double denorm_min = std::numeric_limits<double>::denorm_min();
  const double tricky[] = {0.1,
                           1e-300,
                           denorm_min,
                           -denorm_min,
                           std::numeric_limits<double>::min() / 3,  // subnormal
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           -0.0,
                           0.0,
                           1.0 / 3,
                           12.25,
                           1.366025403784439,
                           std::nextafter(1.0, 2.0),
                           5e-324 * 12345};
  Packing p;
  p.container = {24.78, 2.5, false};
  for (double v : tricky) p.add_disk(v, -v, std::fabs(v) > 0 ? std::fabs(v) : 0.5);
  std::mt19937_64 rng(42);
  for (int i = 0; i < 2000; ++i) {
    double v;
    do v = std::bit_cast<double>(rng());
    while (!std::isfinite(v));
    p.add_disk(v, std::ldexp(static_cast<double>(rng() >> 11), -53) * 24.78, std::fabs(v) > 0 ? std::fabs(v) : 1);
  }
  for (std::size_t i = 1; i < p.size(); ++i) p.s1[i] = static_cast<Support>(i - 1);
  p.s1[0] = support_base;
  p.s2[1] = support_left;
  p.s2[2] = support_right;
  p.set_meta("amplitude", "1.5");
  p.set_meta("tap", "12");

  const Packing q = parse_packing(format_packing(p), "roundtrip");
  ASSERT_EQ(q.size(), p.size());
  EXPECT_TRUE(same_bits(q.container.width, p.container.width));
  EXPECT_TRUE(same_bits(q.container.aperture, p.container.aperture));
  for (std::size_t i = 0; i < p.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(same_bits(q.x[i], p.x[i])) << p.x[i] << " read back as " << q.x[i];
    ASSERT_TRUE(same_bits(q.y[i], p.y[i])) << p.y[i] << " read back as " << q.y[i];
    ASSERT_TRUE(same_bits(q.r[i], p.r[i])) << p.r[i] << " read back as " << q.r[i];
  }
  EXPECT_EQ(q.s1, p.s1);
  EXPECT_EQ(q.s2, p.s2);
  EXPECT_EQ(q.metadata, p.metadata);
  EXPECT_EQ(format_packing(q), format_packing(p));
}

TEST(PackingRoundTrip, HexFloatsAreAccepted) {
  const Packing p = parse_packing(header + "0,0x1.8p+1,-0x1p-1074,0x1p-1,base,\n", "hex");
  EXPECT_EQ(p.x[0], 3.0);
  EXPECT_TRUE(same_bits(p.y[0], -std::numeric_limits<double>::denorm_min()));
  EXPECT_EQ(p.r[0], 0.5);
}

TEST(PackingRoundTrip, EmptyPackingAndCrlf) {
  EXPECT_EQ(parse_packing(header, "empty").size(), 0u);
  const Packing p = parse_packing("# silo-packing 1\r\n# width=10\r\nid,x,y,r,s1,s2\r\n0,1,0.5,0.5,base,\r\n", "crlf");
  EXPECT_EQ(p.size(), 1u);
}

TEST(PackingRoundTrip, MetadataThatCannotBeReadBackIsRefused) {
  Packing p;
  p.set_meta("note", "two words");
  EXPECT_THAT(error_message([&] { format_packing(p); }), HasSubstr("'note'"));
  Packing q;
  q.set_meta("width", "3");
  EXPECT_THAT(error_message([&] { format_packing(q); }), HasSubstr("reserved"));
}

// write_packing streams the text in pieces (a large packing is not held whole):
// the file is format_packing's text byte for byte, over several pieces (3000 rows,
// 140 kB) and with a header of container keys and metadata; refused
// metadata leaves no file behind.
TEST(PackingRoundTrip, TheFileWrittenIsTheFormattedText) {
  Packing p;
  p.container.width = 40;
  p.container.aperture = 2.5;
  p.set_meta("seed", "7");
  for (int i = 0; i < 3000; ++i)
    p.add_disk(0.5 + 0.013 * i, 0.5 + 1e-3 * std::sqrt(i + 1.0), i % 7 == 0 ? 0.45 : 0.5,
               i == 0 ? support_base : i - 1, i > 1 ? i - 2 : support_none);
  const auto dir = test::temp_dir("write-packing");
  io::write_packing(dir / "p.csv", p);
  const std::string text = format_packing(p);
  EXPECT_GT(text.size(), std::size_t{2} << 16);  // (three pieces and more)
  EXPECT_EQ(test::slurp(dir / "p.csv"), text);
  Packing bad = p;
  bad.set_meta("note", "two words");
  EXPECT_THAT(error_message([&] { io::write_packing(dir / "bad.csv", bad); }), HasSubstr("'note'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.csv"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
}

TEST(PackingErrors, MissingColumn) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base\n"), "p.csv:4: expected 6 columns (id,x,y,r,s1,s2), found 5");
}

TEST(PackingErrors, ExtraColumn) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,,7\n"), "p.csv:4: expected 6 columns (id,x,y,r,s1,s2), found 7");
}

TEST(PackingErrors, NonNumericFields) {
  EXPECT_EQ(parse_error(header + "0,one,0.5,0.5,base,\n"), "p.csv:4: x 'one' is not a finite number");
  EXPECT_EQ(parse_error(header + "0,1,0.5x,0.5,base,\n"), "p.csv:4: y '0.5x' is not a finite number");
  EXPECT_EQ(parse_error(header + "0,1,,0.5,base,\n"), "p.csv:4: y '' is not a finite number");
  EXPECT_EQ(parse_error(header + "0,+-1,0.5,0.5,base,\n"), "p.csv:4: x '+-1' is not a finite number");
  EXPECT_EQ(parse_error(header + "0, 1,0.5,0.5,base,\n"), "p.csv:4: x ' 1' is not a finite number");
  EXPECT_EQ(parse_error(header + "zero,1,0.5,0.5,base,\n"), "p.csv:4: id 'zero' is not an integer");
}

TEST(PackingErrors, NanAndInfinity) {
  EXPECT_EQ(parse_error(header + "0,nan,0.5,0.5,base,\n"), "p.csv:4: x 'nan' is not a finite number");
  EXPECT_EQ(parse_error(header + "0,1,inf,0.5,base,\n"), "p.csv:4: y 'inf' is not a finite number");
  EXPECT_EQ(parse_error(header + "0,1,0.5,-infinity,base,\n"), "p.csv:4: r '-infinity' is not a finite number");
  EXPECT_EQ(parse_error(header + "0,1e400,0.5,0.5,base,\n"), "p.csv:4: x '1e400' is not a finite number");
}

TEST(PackingErrors, RadiusNotPositive) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0,base,\n"), "p.csv:4: r '0' must be positive");
  EXPECT_EQ(parse_error(header + "0,1,0.5,-0,base,\n"), "p.csv:4: r '-0' must be positive");
  EXPECT_EQ(parse_error(header + "0,1,0.5,-0.5,base,\n"), "p.csv:4: r '-0.5' must be positive");
}

TEST(PackingErrors, DuplicateOrNonContiguousIds) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,\n0,2,0.5,0.5,base,\n"),
            "p.csv:5: id 0 out of sequence (expected 1)");
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,\n2,2,0.5,0.5,base,\n"),
            "p.csv:5: id 2 out of sequence (expected 1)");
  EXPECT_EQ(parse_error(header + "1,1,0.5,0.5,base,\n"), "p.csv:4: id 1 out of sequence (expected 0)");
  EXPECT_EQ(parse_error(header + "-0,1,0.5,0.5,base,\n"), "p.csv:4: id '-0' is not an integer");
}

TEST(PackingErrors, SupportNamingNoDisk) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,\n1,2,0.5,0.5,7,\n"), "p.csv:5: support '7' names no disk");
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,-1,\n"), "p.csv:4: support '-1' names no disk");
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,floor,\n"),
            "p.csv:4: support 'floor' is not a disk id, base, left, right, hopper-left, hopper-right or obstacle-K");
}

TEST(PackingErrors, SupportNamingTheDiskItself) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,\n1,2,1.5,0.5,0,1\n"), "p.csv:5: disk 1 names itself as support");
}

TEST(PackingErrors, SecondSupportWithoutFirst) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,,base\n"), "p.csv:4: s2 given without s1");
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,base\n"), "p.csv:4: s1 and s2 are the same support");
}

TEST(PackingErrors, EmptyFile) { EXPECT_EQ(parse_error(""), "p.csv: empty packing file"); }

TEST(PackingErrors, TruncatedFile) {
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10 n=3\nid,x,y,r,s1,s2\n0,1,0.5,0.5,base,\n"),
            "p.csv:4: truncated packing file: header says n=3 but 1 disk rows");
  // A cut inside the last row leaves a valid-looking number: the missing line end is the tell.
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10 n=1\nid,x,y,r,s1,s2\n0,1,0.5,0.5,base,"),
            "p.csv:4: truncated packing file: last row has no line end");
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10\n"), "p.csv:2: truncated packing file: no column header");
}

TEST(PackingErrors, WrongMagicLine) {
  EXPECT_THAT(parse_error("# silo-packing 2\n# width=10\nid,x,y,r,s1,s2\n"),
              StartsWith("p.csv:1: not a silo packing file"));
  EXPECT_THAT(parse_error("id,x,y,r,s1,s2\n"), StartsWith("p.csv:1: not a silo packing file"));
}

TEST(PackingErrors, MissingColumnHeader) {
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10\n0,1,0.5,0.5,base,\n"),
            "p.csv:3: expected the column header 'id,x,y,r,s1,s2', got '0,1,0.5,0.5,base,'");
}

TEST(PackingErrors, BadHeaderValues) {
  EXPECT_EQ(parse_error("# silo-packing 1\n# aperture=0\nid,x,y,r,s1,s2\n"), "p.csv:2: header has no width=");
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=-3\nid,x,y,r,s1,s2\n"),
            "p.csv:2: width '-3' is not a positive number");
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10 width=12\nid,x,y,r,s1,s2\n"),
            "p.csv:2: header key 'width' given twice");
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10 aperture=10\nid,x,y,r,s1,s2\n"),
            "p.csv:2: aperture '10' must be smaller than the width 10");
  EXPECT_EQ(parse_error("# silo-packing 1\n# width=10 junk\nid,x,y,r,s1,s2\n"),
            "p.csv:2: header token 'junk' is not key=value");
}

// Found by fuzz/fuzz_packing_reader.cpp: the reader accepted a header value with
// control characters that format_packing then refused to write back.
TEST(PackingErrors, FuzzRegressionControlCharacterInHeader) {
  const std::string text =
      std::string("# silo-packing 1\n# width=24.98 n=0\n# amplitude=\xff") + '\0' + "5\nid,x,y,r,s1,s2\n";
  EXPECT_EQ(parse_error(text), "p.csv:3: header token 'amplitude=\xff\\x005' contains a control character");
  EXPECT_THAT(parse_error("# silo-packing 1\n# width=10\tn=0\nid,x,y,r,s1,s2\n"),
              HasSubstr("p.csv:2: header token 'width=10\\x09n=0' contains a control character"));
}

TEST(PackingErrors, EmptyLineInsideRows) {
  EXPECT_EQ(parse_error(header + "0,1,0.5,0.5,base,\n\n1,2,0.5,0.5,base,\n"),
            "p.csv:5: empty line inside the disk rows");
}

TEST(PackingErrors, MessagesStayOnOneLine) {
  const std::string msg = parse_error(header + "0,1\r\r,0.5,0.5,base,\n");
  EXPECT_EQ(msg.find('\r'), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

}  // namespace
