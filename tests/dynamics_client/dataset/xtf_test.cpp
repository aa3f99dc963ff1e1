#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics_client/dataset/xtf_reader.h"
#include "dynamics_client/dataset/xtf_writer.h"
#include "proto/random.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

// Offsets below are literal numbers from the XTF rev. 35 layout (pyxtf's ctypes
// structures, MB-System's mbr_xtfb1624.c), deliberately not the writer's constants,
// so a shared mistake in xtf_writer.h cannot pass.
constexpr std::size_t kFile = 1024, kPing = 256, kChan = 64;

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

uint16_t U16(const std::vector<uint8_t>& b, std::size_t at) {
  return static_cast<uint16_t>(b[at] | (b[at + 1] << 8));
}
uint32_t U32(const std::vector<uint8_t>& b, std::size_t at) {
  return uint32_t{b[at]} | (uint32_t{b[at + 1]} << 8) | (uint32_t{b[at + 2]} << 16) |
         (uint32_t{b[at + 3]} << 24);
}
float F32(const std::vector<uint8_t>& b, std::size_t at) {
  return std::bit_cast<float>(U32(b, at));
}
double F64(const std::vector<uint8_t>& b, std::size_t at) {
  return std::bit_cast<double>(uint64_t{U32(b, at)} | (uint64_t{U32(b, at + 4)} << 32));
}

uint32_t Bits(float v) { return std::bit_cast<uint32_t>(v); }
uint64_t Bits(double v) { return std::bit_cast<uint64_t>(v); }

XtfFileInfo MakeInfo(uint8_t port_bps, uint32_t port_samples, uint8_t stbd_bps,
                     uint32_t stbd_samples) {
  XtfFileInfo info;
  info.system_name = "Bathyray SSS";
  info.recording_program = "bathyra";
  info.recording_program_version = "1.0";
  info.note = "synthetic survey line 3, seed 42";
  info.ping_period_s = 0.1f;
  info.channels[0] = {"port", 1, port_bps, port_samples, 900.0f, 0.2f, 40.0f, 10.0f, 40.0};
  info.channels[1] = {"starboard", 2, stbd_bps, stbd_samples, 900.0f, 0.2f, 40.0f, 10.0f, 40.0};
  return info;
}

// Random but reproducible pings at whole hundredths of a second.
std::vector<XtfPing> MakePings(const XtfFileInfo& info, int count, uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<XtfPing> pings;
  for (int k = 0; k < count; ++k) {
    XtfPing p;
    p.ping_number = 1000u + 3u * static_cast<uint32_t>(k);
    p.unix_time_s = (179720630000.0 + 7.0 * k) / 100.0;
    p.sensor_x = 500000.0 + 1e4 * rng.NextUniform();
    p.sensor_y = 6e6 + 1e4 * rng.NextUniform();
    p.ship_x = p.sensor_x - 13.25 - rng.NextUniform();
    p.ship_y = p.sensor_y + rng.NextUniform();
    p.heading_deg = static_cast<float>(360.0 * rng.NextUniform());
    p.pitch_deg = static_cast<float>(rng.NextGaussian());
    p.roll_deg = static_cast<float>(-rng.NextGaussian());
    p.altitude_m = static_cast<float>(5.0 + 10.0 * rng.NextUniform());
    p.sensor_depth_m = static_cast<float>(30.0 + rng.NextUniform());
    p.speed_knots = static_cast<float>(3.0 + rng.NextUniform());
    p.sound_velocity_mps = static_cast<float>(1480.0 + 40.0 * rng.NextUniform());
    for (int side = 0; side < 2; ++side) {
      const XtfChannel& c = info.channels[static_cast<std::size_t>(side)];
      std::vector<uint16_t>& s = side == 0 ? p.port : p.starboard;
      s.resize(c.samples);
      const uint64_t mod = c.bytes_per_sample == 1 ? 256 : 65536;
      for (uint16_t& v : s) v = static_cast<uint16_t>(rng.NextU64() % mod);
      s.front() = 0;
      s.back() = static_cast<uint16_t>(mod - 1);  // the extremes must survive too
    }
    pings.push_back(std::move(p));
  }
  return pings;
}

std::string WriteFile(const std::string& path, const XtfFileInfo& info,
                      const std::vector<XtfPing>& pings) {
  XtfWriter w(path, info);
  for (const XtfPing& p : pings) w.Add(p);
  EXPECT_EQ(w.pings(), pings.size());
  w.Close();
  return path;
}

std::string ReadError(const std::string& path) {
  try {
    ReadXtf(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string AddError(XtfWriter& w, const XtfPing& p) {
  try {
    w.Add(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// 8-bit port with 501 samples, 16-bit starboard with 737: 256 + 64 + 501 + 64 + 1474 =
// 2359 bytes, padded to 2368 (37 * 64).
constexpr std::size_t kRecord = 2368;

TEST(XtfTest, RoundTripIsExact) {
  const XtfFileInfo info = MakeInfo(1, 501, 2, 737);
  const std::vector<XtfPing> pings = MakePings(info, 7, 11);
  const std::string path = WriteFile(::testing::TempDir() + "xtf_round_trip.xtf", info, pings);
  const XtfFile f = ReadXtf(path);

  EXPECT_EQ(f.this_file_name, "xtf_round_trip.xtf");
  EXPECT_EQ(f.info.system_name, info.system_name);
  EXPECT_EQ(f.info.recording_program, info.recording_program);
  EXPECT_EQ(f.info.recording_program_version, info.recording_program_version);
  EXPECT_EQ(f.info.note, info.note);
  EXPECT_EQ(Bits(f.info.ping_period_s), Bits(info.ping_period_s));
  for (std::size_t i = 0; i < 2; ++i) {
    const XtfChannel& a = info.channels[i];
    const XtfChannel& b = f.info.channels[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.type_of_channel, a.type_of_channel);
    EXPECT_EQ(b.bytes_per_sample, a.bytes_per_sample);
    EXPECT_EQ(b.samples, a.samples);
    EXPECT_EQ(Bits(b.frequency_khz), Bits(a.frequency_khz));
    EXPECT_EQ(Bits(b.horizontal_beam_angle_deg), Bits(a.horizontal_beam_angle_deg));
    EXPECT_EQ(Bits(b.vertical_beam_angle_deg), Bits(a.vertical_beam_angle_deg));
    EXPECT_EQ(Bits(b.depression_deg), Bits(a.depression_deg));
    EXPECT_EQ(b.slant_range_m, a.slant_range_m);  // 40 is a float
  }
  ASSERT_EQ(f.pings.size(), pings.size());
  for (std::size_t k = 0; k < pings.size(); ++k) {
    const XtfPing& a = pings[k];
    const XtfPing& b = f.pings[k];
    SCOPED_TRACE("ping " + std::to_string(k));
    EXPECT_EQ(b.ping_number, a.ping_number);
    EXPECT_EQ(Bits(b.unix_time_s), Bits(a.unix_time_s));
    EXPECT_EQ(Bits(b.sensor_x), Bits(a.sensor_x));
    EXPECT_EQ(Bits(b.sensor_y), Bits(a.sensor_y));
    EXPECT_EQ(Bits(b.ship_x), Bits(a.ship_x));
    EXPECT_EQ(Bits(b.ship_y), Bits(a.ship_y));
    EXPECT_EQ(Bits(b.heading_deg), Bits(a.heading_deg));
    EXPECT_EQ(Bits(b.pitch_deg), Bits(a.pitch_deg));
    EXPECT_EQ(Bits(b.roll_deg), Bits(a.roll_deg));
    EXPECT_EQ(Bits(b.altitude_m), Bits(a.altitude_m));
    EXPECT_EQ(Bits(b.sensor_depth_m), Bits(a.sensor_depth_m));
    EXPECT_EQ(Bits(b.speed_knots), Bits(a.speed_knots));
    EXPECT_EQ(Bits(b.sound_velocity_mps), Bits(a.sound_velocity_mps));
    EXPECT_EQ(b.port, a.port);
    EXPECT_EQ(b.starboard, a.starboard);
  }
}

TEST(XtfTest, HeaderSizesAndRecordLengths) {
  EXPECT_EQ(xtf::kFileHeaderBytes, kFile);
  EXPECT_EQ(xtf::file::ChanInfo + 6 * xtf::kChanInfoBytes, kFile);
  EXPECT_EQ(xtf::kChanInfoBytes, 128u);
  EXPECT_EQ(xtf::kPingHeaderBytes, kPing);
  EXPECT_EQ(xtf::kPingChanHeaderBytes, kChan);
  for (const auto& [bps0, n0, bps1, n1] :
       std::vector<std::array<uint32_t, 4>>{{1, 501, 2, 737}, {1, 64, 1, 64}, {2, 1, 2, 3}}) {
    const XtfFileInfo info =
        MakeInfo(static_cast<uint8_t>(bps0), n0, static_cast<uint8_t>(bps1), n1);
    const std::string path =
        WriteFile(::testing::TempDir() + "xtf_sizes.xtf", info, MakePings(info, 4, n0));
    const std::vector<uint8_t> b = ReadBytes(path);
    const std::size_t unpadded = kPing + 2 * kChan + n0 * bps0 + n1 * bps1;
    const std::size_t record = (unpadded + 63) / 64 * 64;
    ASSERT_EQ(b.size(), kFile + 4 * record) << bps0 << " " << n0 << " " << bps1 << " " << n1;
    // Walk the packets by NumBytesThisRecord alone, as a generic XTF reader does.
    std::size_t at = kFile;
    int packets = 0;
    while (at < b.size()) {
      const uint32_t n = U32(b, at + 10);
      EXPECT_EQ(U16(b, at), 0xFACE);
      EXPECT_EQ(n % 64, 0u);
      EXPECT_EQ(n, record);
      // The bytes that follow the header are the two channel headers, their samples
      // (counts from each channel header at +42, bytes per sample from CHANINFO at +6)
      // and zeros up to NumBytesThisRecord.
      std::size_t used = kPing;
      for (std::size_t i = 0; i < 2; ++i) {
        const uint32_t samples = U32(b, at + used + 42);
        const uint16_t bps = U16(b, 256 + 128 * i + 6);
        used += kChan + std::size_t{samples} * bps;
      }
      EXPECT_EQ(used, unpadded);
      for (std::size_t j = at + used; j < at + n; ++j) EXPECT_EQ(b[j], 0) << j;
      at += n;
      ++packets;
    }
    EXPECT_EQ(at, b.size());
    EXPECT_EQ(packets, 4);
    EXPECT_EQ(ReadXtf(path).pings.size(), 4u);
  }
}

TEST(XtfTest, FieldsSitAtTheDocumentedOffsets) {
  const XtfFileInfo info = MakeInfo(1, 501, 2, 737);
  const std::vector<XtfPing> pings = MakePings(info, 2, 5);
  const std::vector<uint8_t> b =
      ReadBytes(WriteFile(::testing::TempDir() + "xtf_offsets.xtf", info, pings));
  // XTFFILEHEADER
  EXPECT_EQ(b[0], 0x7B);
  EXPECT_EQ(b[1], 1);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[2])), "bathyra");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[18])), "Bathyray SSS");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[36])), info.note);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[100])), "xtf_offsets.xtf");
  EXPECT_EQ(U16(b, 164), 0);  // NavUnits: metres
  EXPECT_EQ(U16(b, 166), 2);  // NumberOfSonarChannels
  // CHANINFO[0] at 256, CHANINFO[1] at 384
  EXPECT_EQ(b[256], 1);
  EXPECT_EQ(b[384], 2);
  EXPECT_EQ(U16(b, 256 + 6), 1);
  EXPECT_EQ(U16(b, 384 + 6), 2);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(&b[384 + 12])), "starboard");
  EXPECT_EQ(F32(b, 256 + 32), 900.0f);  // Frequency, kHz
  EXPECT_EQ(F32(b, 256 + 36), 0.2f);    // HorizBeamAngle
  EXPECT_EQ(F32(b, 256 + 40), 10.0f);   // TiltAngle
  EXPECT_EQ(F32(b, 256 + 44), 40.0f);   // BeamWidth
  EXPECT_EQ(b[256 + 74], 8);            // SampleFormat: 1-byte integer
  EXPECT_EQ(b[384 + 74], 3);            // SampleFormat: 2-byte integer
  for (std::size_t i = 512; i < kFile; ++i) EXPECT_EQ(b[i], 0) << i;  // unused CHANINFO
  // Second XTFPINGHEADER
  const std::size_t r = kFile + kRecord;
  const XtfPing& p = pings[1];
  EXPECT_EQ(U16(b, r + 0), 0xFACE);
  EXPECT_EQ(b[r + 2], 0);       // XTF_HEADER_SONAR
  EXPECT_EQ(U16(b, r + 4), 2);  // NumChansToFollow
  EXPECT_EQ(U32(b, r + 10), kRecord);
  EXPECT_EQ(U32(b, r + 28), p.ping_number);
  EXPECT_EQ(F32(b, r + 32), p.sound_velocity_mps / 2.0f);
  EXPECT_EQ(F32(b, r + 72), p.sound_velocity_mps);
  EXPECT_EQ(F64(b, r + 128), p.ship_y);
  EXPECT_EQ(F64(b, r + 136), p.ship_x);
  EXPECT_EQ(F32(b, r + 152), p.speed_knots);
  EXPECT_EQ(F64(b, r + 160), p.sensor_y);
  EXPECT_EQ(F64(b, r + 168), p.sensor_x);
  EXPECT_EQ(F32(b, r + 184), 0.0f);  // Layback must stay 0 or viewers move the fish
  EXPECT_EQ(F32(b, r + 192), p.sensor_depth_m);
  EXPECT_EQ(F32(b, r + 196), p.altitude_m);
  EXPECT_EQ(F32(b, r + 204), p.pitch_deg);
  EXPECT_EQ(F32(b, r + 208), p.roll_deg);
  EXPECT_EQ(F32(b, r + 212), p.heading_deg);
  // Its two XTFPINGCHANHEADERs and samples
  const std::size_t c0 = r + kPing, c1 = c0 + kChan + 501;
  EXPECT_EQ(U16(b, c0 + 0), 0);
  EXPECT_EQ(U16(b, c1 + 0), 1);
  EXPECT_EQ(F32(b, c0 + 4), 40.0f);  // SlantRange
  EXPECT_EQ(F32(b, c1 + 16), static_cast<float>(40.0 / (p.sound_velocity_mps / 2.0f)));
  EXPECT_EQ(F32(b, c0 + 20), 0.1f);  // SecondsPerPing
  EXPECT_EQ(U16(b, c0 + 26), 900);   // Frequency, kHz
  EXPECT_EQ(U32(b, c0 + 42), 501u);
  EXPECT_EQ(U32(b, c1 + 42), 737u);
  const double ground = std::sqrt(40.0 * 40.0 - double{p.altitude_m} * p.altitude_m);
  EXPECT_EQ(F32(b, c0 + 8), static_cast<float>(ground));
  for (std::size_t j = 0; j < 501; ++j) ASSERT_EQ(b[c0 + kChan + j], p.port[j]) << j;
  for (std::size_t j = 0; j < 737; ++j) ASSERT_EQ(U16(b, c1 + kChan + 2 * j), p.starboard[j]) << j;
}

TEST(XtfTest, NavUnits3CarriesLongitudeInXAndLatitudeInY) {
  XtfFileInfo info = MakeInfo(1, 64, 2, 64);
  info.nav_units = XtfNavUnits::kLatLonDegrees;
  std::vector<XtfPing> pings = MakePings(info, 3, 11);
  for (std::size_t k = 0; k < pings.size(); ++k) {
    pings[k].sensor_x = 5.35 + 1e-5 * static_cast<double>(k);      // longitude
    pings[k].sensor_y = 43.3 + 3e-5 * static_cast<double>(k);      // latitude
    pings[k].ship_x = pings[k].sensor_x - 1e-6;
    pings[k].ship_y = pings[k].sensor_y + 2e-6;
  }
  const std::string path = WriteFile(::testing::TempDir() + "xtf_latlon.xtf", info, pings);
  const std::vector<uint8_t> b = ReadBytes(path);
  EXPECT_EQ(U16(b, 164), 3);  // NavUnits: lat/lon
  for (std::size_t k = 0; k < pings.size(); ++k) {
    const std::size_t r = kFile + k * (kPing + 2 * kChan + 64 + 2 * 64);
    EXPECT_EQ(F64(b, r + 128), pings[k].ship_y) << "ShipYcoordinate = latitude, ping " << k;
    EXPECT_EQ(F64(b, r + 136), pings[k].ship_x) << "ShipXcoordinate = longitude, ping " << k;
    EXPECT_EQ(F64(b, r + 160), pings[k].sensor_y) << "SensorYcoordinate = latitude, ping " << k;
    EXPECT_EQ(F64(b, r + 168), pings[k].sensor_x) << "SensorXcoordinate = longitude, ping " << k;
  }
  const XtfFile read = ReadXtf(path);
  EXPECT_EQ(read.info.nav_units, XtfNavUnits::kLatLonDegrees);
  ASSERT_EQ(read.pings.size(), pings.size());
  for (std::size_t k = 0; k < pings.size(); ++k) {
    EXPECT_EQ(Bits(read.pings[k].sensor_x), Bits(pings[k].sensor_x));
    EXPECT_EQ(Bits(read.pings[k].sensor_y), Bits(pings[k].sensor_y));
    EXPECT_EQ(Bits(read.pings[k].ship_x), Bits(pings[k].ship_x));
    EXPECT_EQ(Bits(read.pings[k].ship_y), Bits(pings[k].ship_y));
  }
  // A metres file reads back as NavUnits 0.
  EXPECT_EQ(ReadXtf(WriteFile(::testing::TempDir() + "xtf_metres.xtf", MakeInfo(1, 64, 2, 64),
                              MakePings(MakeInfo(1, 64, 2, 64), 1, 11)))
                .info.nav_units,
            XtfNavUnits::kMetres);

  // The writer refuses metres in a lat/lon file, the reader a latitude beyond 90 deg and
  // a NavUnits other than 0 and 3.
  XtfWriter w(::testing::TempDir() + "xtf_latlon_refuse.xtf", info);
  XtfPing p = pings[0];
  p.sensor_x = 690150.0;
  EXPECT_THAT(AddError(w, p), HasSubstr("sensor_x = 690150.000000 is not a longitude in [-180, 180]"));
  p = pings[0];
  p.ship_y = -90.5;
  EXPECT_THAT(AddError(w, p), HasSubstr("ship_y = -90.500000 is not a latitude in [-90, 90]"));
  w.Close();
  const std::string bad = ::testing::TempDir() + "xtf_latlon_bad.xtf";
  std::vector<uint8_t> c = b;
  const double lat = 91.0;
  std::memcpy(&c[kFile + 160], &lat, sizeof lat);
  WriteBytes(bad, c);
  try {
    ReadXtf(bad);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("SensorYcoordinate): NavUnits 3: expected a latitude in [-90, 90], found 91"));
  }
  c = b;
  c[164] = 2;
  WriteBytes(bad, c);
  try {
    ReadXtf(bad);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("NavUnits): expected 0 (metres) or 3 (lat/lon degrees), found 2"));
  }
}

TEST(XtfTest, TimeFieldsOfAKnownDate) {
  // 2026-12-13 23:59:59.99 UTC = 1797206399.99 s; day 347 of a common year.
  const XtfFileInfo info = MakeInfo(1, 64, 1, 64);
  std::vector<XtfPing> pings = MakePings(info, 4, 3);
  pings[0].unix_time_s = 1797206399.99;
  pings[1].unix_time_s = 1797206399.996;  // rounds into the next day and year-day
  pings[2].unix_time_s = 1709208000.0;    // 2024-02-29 12:00:00.00, leap day 60
  pings[3].unix_time_s = 0.0;             // 1970-01-01 00:00:00.00, day 1
  const std::vector<uint8_t> b =
      ReadBytes(WriteFile(::testing::TempDir() + "xtf_time.xtf", info, pings));
  const std::size_t record = 512;  // 256 + 2 * (64 + 64) = 512
  struct Want {
    int year, month, day, hour, minute, second, hsec, julian;
  };
  const Want want[4] = {{2026, 12, 13, 23, 59, 59, 99, 347},
                        {2026, 12, 14, 0, 0, 0, 0, 348},
                        {2024, 2, 29, 12, 0, 0, 0, 60},
                        {1970, 1, 1, 0, 0, 0, 0, 1}};
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t r = kFile + k * record;
    SCOPED_TRACE("ping " + std::to_string(k));
    EXPECT_EQ(U16(b, r + 14), want[k].year);
    EXPECT_EQ(b[r + 16], want[k].month);
    EXPECT_EQ(b[r + 17], want[k].day);
    EXPECT_EQ(b[r + 18], want[k].hour);
    EXPECT_EQ(b[r + 19], want[k].minute);
    EXPECT_EQ(b[r + 20], want[k].second);
    EXPECT_EQ(b[r + 21], want[k].hsec);
    EXPECT_EQ(U16(b, r + 22), want[k].julian);
    EXPECT_EQ(b[r + 148], want[k].hour);  // FixTime = ping time
    EXPECT_EQ(b[r + 151], want[k].hsec);
  }
  const XtfFile f = ReadXtf(::testing::TempDir() + "xtf_time.xtf");
  EXPECT_EQ(f.pings[0].unix_time_s, 1797206399.99);
  EXPECT_EQ(f.pings[1].unix_time_s, 1797206400.0);
  EXPECT_EQ(f.pings[2].unix_time_s, 1709208000.0);
  EXPECT_EQ(f.pings[3].unix_time_s, 0.0);
  EXPECT_EQ(xtf::DayOfYear(2024, 12, 31), 366);
  EXPECT_EQ(xtf::DayOfYear(2100, 12, 31), 365);  // not a leap year
  EXPECT_EQ(xtf::DaysInMonth(2000, 2), 29);
}

TEST(XtfTest, TimesBetweenHundredthsComeBackRoundedWithinFiveMilliseconds) {
  SplitMix64 rng(99);
  for (int i = 0; i < 20000; ++i) {
    const double t = 4.1e9 * rng.NextUniform();  // 1970 .. 2099
    const double q = XtfQuantizeTime(t);
    ASSERT_LE(std::abs(q - t), 0.005 + 1e-6) << t;
    ASSERT_EQ(q, std::round(q * 100.0) / 100.0) << t;  // a whole hundredth
    const double cs = std::floor(t * 100.0);
    ASSERT_EQ(XtfQuantizeTime(cs / 100.0), cs / 100.0) << t;  // hundredths are fixed points
  }
  EXPECT_THROW(XtfQuantizeTime(-0.01), std::invalid_argument);
  EXPECT_THROW(XtfQuantizeTime(std::nan("")), std::invalid_argument);
}

TEST(XtfTest, CorruptionIsNamedWithItsOffset) {
  const XtfFileInfo info = MakeInfo(1, 501, 2, 737);
  const std::string path =
      WriteFile(::testing::TempDir() + "xtf_good.xtf", info, MakePings(info, 3, 8));
  const std::vector<uint8_t> good = ReadBytes(path);
  const std::string bad = ::testing::TempDir() + "xtf_bad.xtf";
  const std::size_t second = kFile + kRecord;

  std::vector<uint8_t> b = good;
  b[second] = 0xCE;
  b[second + 1] = 0xFB;
  WriteBytes(bad, b);
  std::string e = ReadError(bad);
  EXPECT_THAT(e, HasSubstr("byte offset " + std::to_string(second) + " "));
  EXPECT_THAT(e, HasSubstr("ping 1 XTFPINGHEADER.MagicNumber"));
  EXPECT_THAT(e, HasSubstr("expected 0xFACE, found 0xFBCE"));

  b.assign(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(second + 1000));
  WriteBytes(bad, b);
  e = ReadError(bad);
  EXPECT_THAT(e, HasSubstr("byte offset " + std::to_string(second)));
  EXPECT_THAT(e, HasSubstr("truncated: 1000 bytes left, the record needs 2368"));

  b.assign(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(second + 100));
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad), HasSubstr("truncated: 100 bytes left, the ping header needs 256"));

  b.assign(good.begin(), good.begin() + 1000);
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad), HasSubstr("XTFFILEHEADER): truncated: file has 1000 bytes"));

  b = good;
  b[second + 10] = static_cast<uint8_t>(b[second + 10] + 1);  // NumBytesThisRecord 2369
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad), HasSubstr("2369 is not a multiple of 64"));

  b = good;
  b[second + 10] = static_cast<uint8_t>(b[second + 10] +
                                        64);  // a multiple of 64, but not the size of what follows
  WriteBytes(bad, b);
  e = ReadError(bad);
  EXPECT_THAT(e, HasSubstr("byte offset " + std::to_string(second + 10)));
  EXPECT_THAT(e, HasSubstr("expected 2368, found 2432"));

  b = good;
  b[second + kRecord - 1] = 7;  // last padding byte
  WriteBytes(bad, b);
  e = ReadError(bad);
  EXPECT_THAT(e, HasSubstr("byte offset " + std::to_string(second + kRecord - 1)));
  EXPECT_THAT(e, HasSubstr("ping 1 padding to 64"));

  b = good;
  b[second + kPing + 42] = static_cast<uint8_t>(b[second + kPing + 42] + 1);  // port NumSamples
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad), HasSubstr("ping 1 XTFPINGCHANHEADER[0].NumSamples"));

  b = good;
  b[second + 22] = static_cast<uint8_t>(b[second + 22] + 1);  // JulianDay disagrees with the date
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad), HasSubstr("ping 1 XTFPINGHEADER.JulianDay"));

  b = good;
  b[256 + 6] = 3;  // CHANINFO[0].BytesPerSample
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad),
              HasSubstr("byte offset 262 (XTFFILEHEADER.ChanInfo[0].BytesPerSample)"));

  b = good;
  b[0] = 0x7C;
  WriteBytes(bad, b);
  EXPECT_THAT(ReadError(bad), HasSubstr("byte offset 0 (XTFFILEHEADER.FileFormat): expected 123"));

  EXPECT_THAT(ReadError(::testing::TempDir() + "xtf_missing.xtf"), HasSubstr("cannot open"));
  EXPECT_EQ(ReadXtf(path).pings.size(), 3u);  // the good file is still good
}

TEST(XtfTest, WriterRefusesWhatTheFileCannotHold) {
  const XtfFileInfo info = MakeInfo(1, 64, 2, 64);
  std::vector<XtfPing> pings = MakePings(info, 3, 4);
  const std::string path = ::testing::TempDir() + "xtf_refuse.xtf";
  XtfWriter w(path, info);
  w.Add(pings[0]);
  w.Add(pings[1]);
  XtfPing p = pings[2];
  p.port[17] = 256;
  EXPECT_THAT(AddError(w, p), HasSubstr("ping 2 (ping_number 1006) port[17] = 256 does not fit "
                                        "bytes_per_sample 1"));
  p = pings[2];
  p.starboard.pop_back();
  EXPECT_THAT(AddError(w, p), HasSubstr("starboard has 63 samples, the channel 64"));
  p = pings[2];
  p.sound_velocity_mps = 0.0f;
  EXPECT_THAT(AddError(w, p), HasSubstr("sound_velocity_mps"));
  p = pings[2];
  p.sensor_x = std::nan("");
  EXPECT_THAT(AddError(w, p), HasSubstr("sensor_x"));
  p = pings[2];
  p.unix_time_s = -1.0;
  EXPECT_THAT(AddError(w, p), HasSubstr("unix_time_s"));
  EXPECT_EQ(w.pings(), 2u);
  w.Close();
  EXPECT_EQ(ReadXtf(path).pings.size(), 2u);  // rejected pings left no bytes behind

  const auto ctor_error = [&path](const XtfFileInfo& bad_info) -> std::string {
    try {
      XtfWriter unused(path, bad_info);
    } catch (const std::invalid_argument& ex) {
      return ex.what();
    }
    return "(no error)";
  };
  XtfFileInfo bad = info;
  bad.channels[0].type_of_channel = 2;
  EXPECT_THAT(ctor_error(bad), HasSubstr("channels[0].type_of_channel = 2, expected 1"));
  bad = info;
  bad.channels[1].bytes_per_sample = 4;
  EXPECT_THAT(ctor_error(bad), HasSubstr("channels[1].bytes_per_sample = 4"));
  bad = info;
  bad.channels[1].name = "a name of sixteen";
  EXPECT_THAT(ctor_error(bad), HasSubstr("channels[1].name"));
  bad = info;
  bad.recording_program = "bathyray";  // 8 characters leave no room for the NUL
  EXPECT_THAT(ctor_error(bad), HasSubstr("recording_program"));
  bad = info;
  bad.note = "tab\there";
  EXPECT_THAT(ctor_error(bad), HasSubstr("not printable ASCII"));
  bad = info;
  bad.channels[0].slant_range_m = 0.0;
  EXPECT_THAT(ctor_error(bad), HasSubstr("channels[0].slant_range_m"));
  EXPECT_THROW(XtfWriter("/nonexistent_dir/x.xtf", info), std::runtime_error);
}

TEST(XtfTest, SameInputGivesIdenticalBytes) {
  const XtfFileInfo info = MakeInfo(2, 300, 1, 301);
  const std::vector<XtfPing> pings = MakePings(info, 5, 21);
  const std::string dir_a = ::testing::TempDir() + "xtf_twice_a";
  const std::string dir_b = ::testing::TempDir() + "xtf_twice_b";
  std::filesystem::create_directories(dir_a);
  std::filesystem::create_directories(dir_b);
  const std::vector<uint8_t> a = ReadBytes(WriteFile(dir_a + "/line.xtf", info, pings));
  const std::vector<uint8_t> b = ReadBytes(WriteFile(dir_b + "/line.xtf", info, pings));
  ASSERT_EQ(a.size(), kFile + 5 * 1344u);  // 256 + 64 + 600 + 64 + 301 = 1285, padded
  EXPECT_TRUE(a == b);
  std::vector<XtfPing> other = pings;
  other[4].starboard[300] = 17;
  const std::vector<uint8_t> c = ReadBytes(WriteFile(dir_b + "/line.xtf", info, other));
  EXPECT_FALSE(a == c);  // the comparison can fail
}

}  // namespace
}  // namespace bathyray
