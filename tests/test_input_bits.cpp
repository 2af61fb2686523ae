// One bit-depth rule for 16-bit frames: --input-bits, else the PNG's sBIT chunk, else the
// highest set bit (of the pair, for stereo), so 12-bit data in the low bits keeps its range.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "uav/error.hpp"
#include "uav/image_io.hpp"

namespace uav {
namespace {

std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

// A 16-bit grey PNG of `m`, with an sBIT chunk of `bits` after IHDR when bits > 0.
std::string write_png16(const std::string& path, const cv::Mat& m, int bits) {
  std::vector<uchar> png;
  EXPECT_TRUE(cv::imencode(".png", m, png));
  if (bits > 0) {
    const std::size_t ihdr_end = 8 + 8 + 13 + 4;  // signature, IHDR head, data, CRC
    unsigned char chunk[13] = {0, 0, 0, 1, 's', 'B', 'I', 'T', static_cast<unsigned char>(bits)};
    const std::uint32_t crc = crc32(chunk + 4, 5);
    for (int i = 0; i < 4; ++i) chunk[9 + i] = static_cast<unsigned char>(crc >> (24 - 8 * i));
    png.insert(png.begin() + std::ptrdiff_t(ihdr_end), chunk, chunk + 13);
  }
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  return path;
}

cv::Mat ramp16(int max_value) {
  cv::Mat m(8, 64, CV_16UC1);
  for (int x = 0; x < 64; ++x) m.col(x).setTo(x * max_value / 63);
  return m;
}

double max_of(const cv::Mat& m) {
  double hi = 0;
  cv::minMaxLoc(m, nullptr, &hi);
  return hi;
}

TEST(InputBits, TwelveBitDataInSixteenBitFilesKeepsItsRange) {
  const std::string d = testkit::scratch_dir("input_bits");
  const std::string f = write_png16(d + "/twelve.png", ramp16(4095), 0);
  const cv::Mat g = read_image_gray(f);
  ASSERT_EQ(g.type(), CV_8UC1);
  EXPECT_EQ(max_of(g), 255);                      // 4095 / 16 (the old 1/256 gave 16)
  EXPECT_EQ(max_of(read_image_gray(f, 16)), 16);  // --input-bits 16: the whole 16-bit range
  EXPECT_EQ(max_of(read_image_gray(f, 12)), 255);
  EXPECT_THROW(read_image_gray(f, 7), Error);
}

TEST(InputBits, SignificantBitsChunkDecides) {
  const std::string d = testkit::scratch_dir("input_bits_sbit");
  // 10-bit values in a file that says 12 significant bits: scaled as 12-bit (1023 / 16).
  const std::string f = write_png16(d + "/sbit12.png", ramp16(1023), 12);
  EXPECT_EQ(png_significant_bits(f), 12);
  EXPECT_EQ(max_of(read_image_gray(f)), 64);
  EXPECT_EQ(png_significant_bits(write_png16(d + "/none.png", ramp16(1023), 0)), 0);
}

TEST(InputBits, BothViewsOfAPairScaleAlike) {
  const std::string d = testkit::scratch_dir("input_bits_pair");
  const std::string l = write_png16(d + "/l.png", ramp16(4095), 0);
  const std::string r = write_png16(d + "/r.png", ramp16(2047), 0);  // a darker right view
  cv::Mat left, right;
  read_pair_gray(l, r, 0, left, right);
  EXPECT_EQ(max_of(left), 255);
  EXPECT_EQ(max_of(right), 128);  // 2047 / 16, not stretched to 255 on its own
  EXPECT_EQ(highest_set_bit(ramp16(4095), ramp16(2047)), 12);
  EXPECT_EQ(highest_set_bit(ramp16(100)), 8);
}

}  // namespace
}  // namespace uav
