#include "dynamics_client/dataset/xtf_reader.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "proto/checks.h"

namespace bathyray {
namespace {

using namespace xtf;

std::string Hex(uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << std::uppercase << v;
  return s.str();
}

class Parser {
 public:
  Parser(const std::string& path, std::vector<uint8_t> bytes)
      : path_(path), bytes_(std::move(bytes)) {}

  XtfFile Parse() {
    XtfFile out;
    ParseFileHeader(out);
    std::size_t at = kFileHeaderBytes;
    while (at < bytes_.size()) {
      ParsePing(at, out);
      at += record_bytes_;
    }
    return out;
  }

 private:
  [[noreturn]] void Fail(std::size_t offset, const std::string& field,
                         const std::string& what) const {
    Throw<std::runtime_error>("ReadXtf(", path_, "): byte offset ", offset, " (", field,
                              "): ", what);
  }

  const uint8_t* At(std::size_t offset) const { return bytes_.data() + offset; }

  void ExpectU(std::size_t offset, std::size_t size, uint64_t expected,
               const std::string& field) const {
    const uint64_t found = size == 1   ? *At(offset)
                           : size == 2 ? GetU16(At(offset))
                                       : GetU32(At(offset));
    if (found != expected) {
      Fail(offset, field,
           "expected " + std::to_string(expected) + ", found " + std::to_string(found));
    }
  }

  // NavUnits 3: the X/Ycoordinate pair at these offsets is a longitude and a latitude.
  void ExpectLonLat(std::size_t x_offset, std::size_t y_offset, const std::string& field) const {
    const double lon_deg = GetF64(At(x_offset)), lat_deg = GetF64(At(y_offset));
    if (!(std::abs(lon_deg) <= 180.0)) {
      Fail(x_offset, field + "Xcoordinate",
           "NavUnits 3: expected a longitude in [-180, 180], found " + std::to_string(lon_deg));
    }
    if (!(std::abs(lat_deg) <= 90.0)) {
      Fail(y_offset, field + "Ycoordinate",
           "NavUnits 3: expected a latitude in [-90, 90], found " + std::to_string(lat_deg));
    }
  }

  void ExpectZero(std::size_t offset, std::size_t len, const std::string& field) const {
    for (std::size_t i = 0; i < len; ++i) {
      if (bytes_[offset + i] != 0) {
        Fail(offset + i, field,
             "reserved/unused byte must be 0, found " + std::to_string(bytes_[offset + i]));
      }
    }
  }

  float FiniteF32(std::size_t offset, const std::string& field) const {
    const float v = GetF32(At(offset));
    if (!std::isfinite(v)) Fail(offset, field, "not a finite float");
    return v;
  }

  double FiniteF64(std::size_t offset, const std::string& field) const {
    const double v = GetF64(At(offset));
    if (!std::isfinite(v)) Fail(offset, field, "not a finite double");
    return v;
  }

  std::string Text(std::size_t offset, std::size_t len, const std::string& field) const {
    std::string text;
    std::size_t i = 0;
    for (; i < len && bytes_[offset + i] != 0; ++i) {
      const uint8_t ch = bytes_[offset + i];
      if (ch < 0x20 || ch > 0x7E) {
        Fail(offset + i, field, "character " + std::to_string(ch) + " is not printable ASCII");
      }
      text.push_back(static_cast<char>(ch));
    }
    if (i == len) Fail(offset, field, "text of " + std::to_string(len) + " bytes has no NUL");
    ExpectZero(offset + i, len - i, field + " (padding after the NUL)");
    return text;
  }

  void ParseFileHeader(XtfFile& out) {
    if (bytes_.size() < kFileHeaderBytes) {
      Fail(0, "XTFFILEHEADER",
           "truncated: file has " + std::to_string(bytes_.size()) + " bytes, the header needs " +
               std::to_string(kFileHeaderBytes));
    }
    const std::string f = "XTFFILEHEADER.";
    ExpectU(file::FileFormat, 1, kFileFormat, f + "FileFormat");
    ExpectU(file::SystemType, 1, kSystemType, f + "SystemType");
    XtfFileInfo& info = out.info;
    info.recording_program =
        Text(file::RecordingProgramName, file::RecordingProgramNameLen, f + "RecordingProgramName");
    info.recording_program_version =
        Text(file::RecordingProgramVersion, file::RecordingProgramVersionLen,
             f + "RecordingProgramVersion");
    info.system_name = Text(file::SonarName, file::SonarNameLen, f + "SonarName");
    ExpectU(file::SonarType, 2, 0, f + "SonarType");
    info.note = Text(file::NoteString, file::NoteStringLen, f + "NoteString");
    out.this_file_name = Text(file::ThisFileName, file::ThisFileNameLen, f + "ThisFileName");
    const uint16_t nav_units = GetU16(At(file::NavUnits));
    if (nav_units != static_cast<uint16_t>(XtfNavUnits::kMetres) &&
        nav_units != static_cast<uint16_t>(XtfNavUnits::kLatLonDegrees)) {
      Fail(file::NavUnits, f + "NavUnits",
           "expected 0 (metres) or 3 (lat/lon degrees), found " + std::to_string(nav_units));
    }
    info.nav_units = static_cast<XtfNavUnits>(nav_units);
    nav_units_ = info.nav_units;
    ExpectU(file::NumberOfSonarChannels, 2, 2, f + "NumberOfSonarChannels");
    ExpectU(file::NumberOfBathymetryChannels, 2, 0, f + "NumberOfBathymetryChannels");
    ExpectU(file::NumberOfSnippetChannels, 1, 0, f + "NumberOfSnippetChannels");
    ExpectU(file::NumberOfForwardLookArrays, 1, 0, f + "NumberOfForwardLookArrays");
    ExpectU(file::NumberOfEchoStrengthChannels, 2, 0, f + "NumberOfEchoStrengthChannels");
    ExpectU(file::NumberOfInterferometryChannels, 1, 0, f + "NumberOfInterferometryChannels");
    ExpectZero(file::Reserved1, file::ChanInfo - file::Reserved1, f + "Reserved1..MRUOffsetRoll");
    for (std::size_t i = 0; i < kChanInfoCount; ++i) {
      const std::size_t base = file::ChanInfo + i * kChanInfoBytes;
      const std::string c = f + "ChanInfo[" + std::to_string(i) + "].";
      if (i >= 2) {
        ExpectZero(base, kChanInfoBytes, c + "(unused channel)");
        continue;
      }
      XtfChannel& ch = info.channels[i];
      ch.type_of_channel = bytes_[base + chan::TypeOfChannel];
      ExpectU(base + chan::TypeOfChannel, 1, i == 0 ? 1u : 2u, c + "TypeOfChannel");
      ExpectU(base + chan::SubChannelNumber, 1, i, c + "SubChannelNumber");
      ExpectU(base + chan::CorrectionFlags, 2, 1, c + "CorrectionFlags (1 = slant range)");
      ExpectU(base + chan::UniPolar, 2, 1, c + "UniPolar");
      const uint16_t bps = GetU16(At(base + chan::BytesPerSample));
      if (bps != 1 && bps != 2) {
        Fail(base + chan::BytesPerSample, c + "BytesPerSample",
             "expected 1 or 2, found " + std::to_string(bps));
      }
      ch.bytes_per_sample = static_cast<uint8_t>(bps);
      ch.samples = GetU32(At(base + chan::Reserved));
      if (ch.samples == 0) Fail(base + chan::Reserved, c + "Reserved (samples)", "is 0");
      ch.name = Text(base + chan::ChannelName, chan::ChannelNameLen, c + "ChannelName");
      ExpectZero(base + chan::VoltScale, 4, c + "VoltScale");
      ch.frequency_khz = FiniteF32(base + chan::Frequency, c + "Frequency");
      ch.horizontal_beam_angle_deg = FiniteF32(base + chan::HorizBeamAngle, c + "HorizBeamAngle");
      ch.depression_deg = FiniteF32(base + chan::TiltAngle, c + "TiltAngle");
      ch.vertical_beam_angle_deg = FiniteF32(base + chan::BeamWidth, c + "BeamWidth");
      ExpectZero(base + chan::OffsetX, chan::SampleFormat - chan::OffsetX,
                 c + "OffsetX..BeamsPerArray");
      ExpectU(base + chan::SampleFormat, 1,
              bps == 1 ? uint64_t{kSampleFormatUint8} : uint64_t{kSampleFormatUint16},
              c + "SampleFormat");
      ExpectZero(base + chan::ReservedArea2, chan::ReservedArea2Len, c + "ReservedArea2");
    }
    record_bytes_ = SonarRecordBytes(info.channels);
  }

  void ParsePing(std::size_t r, XtfFile& out) {
    const std::size_t k = out.pings.size();
    const std::string p = "ping " + std::to_string(k) + " XTFPINGHEADER.";
    const std::size_t left = bytes_.size() - r;
    if (left < kPingHeaderBytes) {
      Fail(r, p.substr(0, p.size() - 1),
           "truncated: " + std::to_string(left) + " bytes left, the ping header needs " +
               std::to_string(kPingHeaderBytes));
    }
    const uint16_t magic = GetU16(At(r + ping::MagicNumber));
    if (magic != kMagicNumber) {
      Fail(r + ping::MagicNumber, p + "MagicNumber",
           "expected " + Hex(kMagicNumber) + ", found " + Hex(magic));
    }
    ExpectU(r + ping::HeaderType, 1, kHeaderTypeSonar, p + "HeaderType (0 = XTF_HEADER_SONAR)");
    ExpectU(r + ping::SubChannelNumber, 1, 0, p + "SubChannelNumber");
    ExpectU(r + ping::NumChansToFollow, 2, 2, p + "NumChansToFollow");
    ExpectZero(r + ping::Reserved1, 4, p + "Reserved1");
    const uint32_t n = GetU32(At(r + ping::NumBytesThisRecord));
    if (n % kRecordGranule != 0) {
      Fail(r + ping::NumBytesThisRecord, p + "NumBytesThisRecord",
           std::to_string(n) + " is not a multiple of 64");
    }
    ExpectU(r + ping::NumBytesThisRecord, 4, record_bytes_,
            p + "NumBytesThisRecord (header + 2 channels + samples, padded to 64)");
    if (left < record_bytes_) {
      Fail(r, p + "NumBytesThisRecord",
           "truncated: " + std::to_string(left) + " bytes left, the record needs " +
               std::to_string(record_bytes_));
    }

    XtfPing ping_out;
    CalendarTime t;
    t.year = GetU16(At(r + ping::Year));
    t.month = bytes_[r + ping::Month];
    t.day = bytes_[r + ping::Day];
    t.hour = bytes_[r + ping::Hour];
    t.minute = bytes_[r + ping::Minute];
    t.second = bytes_[r + ping::Second];
    t.hseconds = bytes_[r + ping::HSeconds];
    if (t.year < 1970) Fail(r + ping::Year, p + "Year", std::to_string(t.year) + " < 1970");
    if (t.month < 1 || t.month > 12) {
      Fail(r + ping::Month, p + "Month", std::to_string(t.month) + " outside 1..12");
    }
    if (t.day < 1 || t.day > DaysInMonth(t.year, t.month)) {
      Fail(r + ping::Day, p + "Day", std::to_string(t.day) + " outside the month");
    }
    if (t.hour > 23) Fail(r + ping::Hour, p + "Hour", std::to_string(t.hour) + " > 23");
    if (t.minute > 59) Fail(r + ping::Minute, p + "Minute", std::to_string(t.minute) + " > 59");
    if (t.second > 59) Fail(r + ping::Second, p + "Second", std::to_string(t.second) + " > 59");
    if (t.hseconds > 99) {
      Fail(r + ping::HSeconds, p + "HSeconds", std::to_string(t.hseconds) + " > 99");
    }
    ExpectU(r + ping::JulianDay, 2, static_cast<uint64_t>(DayOfYear(t.year, t.month, t.day)),
            p + "JulianDay (day of the year)");
    t.julian_day = GetU16(At(r + ping::JulianDay));
    ping_out.unix_time_s = UnixFromCalendar(t);
    ExpectZero(r + ping::EventNumber, 4, p + "EventNumber");
    ping_out.ping_number = GetU32(At(r + ping::PingNumber));

    const float half_c = FiniteF32(r + ping::SoundVelocity, p + "SoundVelocity");
    if (!(half_c > 0.0f)) Fail(r + ping::SoundVelocity, p + "SoundVelocity", "not > 0");
    ExpectZero(r + ping::OceanTide, ping::ComputedSoundVelocity - ping::OceanTide,
               p + "OceanTide..Pressure");
    const float c = FiniteF32(r + ping::ComputedSoundVelocity, p + "ComputedSoundVelocity");
    if (c != half_c * 2.0f) {
      Fail(r + ping::ComputedSoundVelocity, p + "ComputedSoundVelocity",
           "expected 2 * SoundVelocity = " + std::to_string(half_c * 2.0f) + ", found " +
               std::to_string(c));
    }
    ping_out.sound_velocity_mps = c;
    ExpectZero(r + ping::MagX, ping::ShipYcoordinate - ping::MagX, p + "MagX..ShipGyro");
    ping_out.ship_y = FiniteF64(r + ping::ShipYcoordinate, p + "ShipYcoordinate");
    ping_out.ship_x = FiniteF64(r + ping::ShipXcoordinate, p + "ShipXcoordinate");
    ExpectZero(r + ping::ShipAltitude, 4, p + "ShipAltitude, ShipDepth");
    ExpectU(r + ping::FixTimeHour, 1, t.hour, p + "FixTimeHour (= ping time)");
    ExpectU(r + ping::FixTimeMinute, 1, t.minute, p + "FixTimeMinute (= ping time)");
    ExpectU(r + ping::FixTimeSecond, 1, t.second, p + "FixTimeSecond (= ping time)");
    ExpectU(r + ping::FixTimeHsecond, 1, t.hseconds, p + "FixTimeHsecond (= ping time)");
    ping_out.speed_knots = FiniteF32(r + ping::SensorSpeed, p + "SensorSpeed");
    ExpectZero(r + ping::KP, 4, p + "KP");
    ping_out.sensor_y = FiniteF64(r + ping::SensorYcoordinate, p + "SensorYcoordinate");
    ping_out.sensor_x = FiniteF64(r + ping::SensorXcoordinate, p + "SensorXcoordinate");
    if (nav_units_ == XtfNavUnits::kLatLonDegrees) {
      ExpectLonLat(r + ping::SensorXcoordinate, r + ping::SensorYcoordinate, p + "Sensor");
      ExpectLonLat(r + ping::ShipXcoordinate, r + ping::ShipYcoordinate, p + "Ship");
    }
    ExpectZero(r + ping::SonarStatus, ping::SensorDepth - ping::SonarStatus,
               p + "SonarStatus..CableTension");
    ping_out.sensor_depth_m = FiniteF32(r + ping::SensorDepth, p + "SensorDepth");
    ping_out.altitude_m = FiniteF32(r + ping::SensorPrimaryAltitude, p + "SensorPrimaryAltitude");
    ExpectZero(r + ping::SensorAuxAltitude, 4, p + "SensorAuxAltitude");
    ping_out.pitch_deg = FiniteF32(r + ping::SensorPitch, p + "SensorPitch");
    ping_out.roll_deg = FiniteF32(r + ping::SensorRoll, p + "SensorRoll");
    ping_out.heading_deg = FiniteF32(r + ping::SensorHeading, p + "SensorHeading");
    ExpectZero(r + ping::Heave, kPingHeaderBytes - ping::Heave, p + "Heave..ReservedSpace2");

    std::size_t at = r + kPingHeaderBytes;
    for (std::size_t i = 0; i < 2; ++i) {
      XtfChannel& ch = out.info.channels[i];
      const std::string h =
          "ping " + std::to_string(k) + " XTFPINGCHANHEADER[" + std::to_string(i) + "].";
      ExpectU(at + pchan::ChannelNumber, 2, i, h + "ChannelNumber");
      ExpectZero(at + pchan::DownsampleMethod, 2, h + "DownsampleMethod");
      const float range_m = FiniteF32(at + pchan::SlantRange, h + "SlantRange");
      if (!(range_m > 0.0f)) Fail(at + pchan::SlantRange, h + "SlantRange", "not > 0");
      if (k == 0) {
        ch.slant_range_m = range_m;
      } else if (static_cast<double>(range_m) != ch.slant_range_m) {
        Fail(at + pchan::SlantRange, h + "SlantRange",
             "changed from " + std::to_string(ch.slant_range_m) + " to " + std::to_string(range_m));
      }
      const float ground_m = FiniteF32(at + pchan::GroundRange, h + "GroundRange");
      if (!(ground_m >= 0.0f && ground_m <= range_m)) {
        Fail(at + pchan::GroundRange, h + "GroundRange",
             std::to_string(ground_m) + " outside [0, SlantRange]");
      }
      ExpectZero(at + pchan::TimeDelay, 4, h + "TimeDelay");
      const float duration_s = GetF32(At(at + pchan::TimeDuration));
      const float want_duration_s = static_cast<float>(double{range_m} / double{half_c});
      if (duration_s != want_duration_s) {
        Fail(at + pchan::TimeDuration, h + "TimeDuration",
             "expected SlantRange / SoundVelocity = " + std::to_string(want_duration_s) +
                 ", found " + std::to_string(duration_s));
      }
      const float period_s = FiniteF32(at + pchan::SecondsPerPing, h + "SecondsPerPing");
      if (k == 0 && i == 0) {
        out.info.ping_period_s = period_s;
      } else if (period_s != out.info.ping_period_s) {
        Fail(at + pchan::SecondsPerPing, h + "SecondsPerPing",
             "changed from " + std::to_string(out.info.ping_period_s) + " to " +
                 std::to_string(period_s));
      }
      ExpectZero(at + pchan::ProcessingFlags, 2, h + "ProcessingFlags");
      ExpectU(at + pchan::Frequency, 2, static_cast<uint64_t>(std::lround(ch.frequency_khz)),
              h + "Frequency (kHz, = CHANINFO.Frequency rounded)");
      ExpectZero(at + pchan::InitialGainCode, pchan::NumSamples - pchan::InitialGainCode,
                 h + "InitialGainCode..ContactType");
      ExpectU(at + pchan::NumSamples, 4, ch.samples, h + "NumSamples (= CHANINFO samples)");
      ExpectZero(at + pchan::MillivoltScale, kPingChanHeaderBytes - pchan::MillivoltScale,
                 h + "MillivoltScale..ReservedSpace");
      at += kPingChanHeaderBytes;
      std::vector<uint16_t>& s = i == 0 ? ping_out.port : ping_out.starboard;
      s.resize(ch.samples);
      if (ch.bytes_per_sample == 1) {
        for (uint16_t& v : s) v = bytes_[at++];
      } else {
        for (uint16_t& v : s) {
          v = GetU16(At(at));
          at += 2;
        }
      }
    }
    ExpectZero(at, r + record_bytes_ - at, "ping " + std::to_string(k) + " padding to 64");
    out.pings.push_back(std::move(ping_out));
  }

  std::string path_;
  std::vector<uint8_t> bytes_;
  XtfNavUnits nav_units_ = XtfNavUnits::kMetres;  // the file header's
  std::size_t record_bytes_ = 0;
};

}  // namespace

XtfFile ReadXtf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("ReadXtf: cannot open " + path);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("ReadXtf: reading " + path + " failed");
  return Parser(path, std::move(bytes)).Parse();
}

}  // namespace bathyray
