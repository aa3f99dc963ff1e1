#include "dynamics_client/dataset/xtf_writer.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace bathyray {
namespace xtf {
namespace {

constexpr int64_t kCentisecondsPerDay = 8640000;
constexpr double kUnixTimeLimit_s = 253402300800.0;  // 10000-01-01T00:00:00Z

// Howard Hinnant's days_from_civil / civil_from_days (proleptic Gregorian calendar),
// exact for every date from year 0 on.
int64_t DaysFromCivil(int64_t y, int64_t m, int64_t d) {
  y -= m <= 2 ? 1 : 0;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int64_t yoe = y - era * 400;
  const int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

void CivilFromDays(int64_t z, int64_t& y, int64_t& m, int64_t& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = yoe + era * 400 + (m <= 2 ? 1 : 0);
}

bool IsLeap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

}  // namespace

int DaysInMonth(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) return 0;
  return kDays[month - 1] + (month == 2 && IsLeap(year) ? 1 : 0);
}

int DayOfYear(int year, int month, int day) {
  return static_cast<int>(DaysFromCivil(year, month, day) - DaysFromCivil(year, 1, 1)) + 1;
}

CalendarTime CalendarFromUnix(double unix_time_s) {
  if (!(unix_time_s >= 0.0 && unix_time_s < kUnixTimeLimit_s)) {
    throw std::invalid_argument("XTF ping time unix_time_s = " + std::to_string(unix_time_s) +
                                " is outside [0, 253402300800) (1970..9999 UTC)");
  }
  const int64_t cs = std::llround(unix_time_s * 100.0);
  if (cs >= static_cast<int64_t>(kUnixTimeLimit_s) * 100) {
    throw std::invalid_argument("XTF ping time unix_time_s = " + std::to_string(unix_time_s) +
                                " rounds to year 10000");
  }
  int64_t y = 0, m = 0, d = 0;
  CivilFromDays(cs / kCentisecondsPerDay, y, m, d);
  const int64_t in_day = cs % kCentisecondsPerDay;
  CalendarTime t;
  t.year = static_cast<uint16_t>(y);
  t.month = static_cast<uint8_t>(m);
  t.day = static_cast<uint8_t>(d);
  t.hour = static_cast<uint8_t>(in_day / 360000);
  t.minute = static_cast<uint8_t>(in_day / 6000 % 60);
  t.second = static_cast<uint8_t>(in_day / 100 % 60);
  t.hseconds = static_cast<uint8_t>(in_day % 100);
  t.julian_day = static_cast<uint16_t>(DayOfYear(t.year, t.month, t.day));
  return t;
}

double UnixFromCalendar(const CalendarTime& t) {
  const int64_t cs = DaysFromCivil(t.year, t.month, t.day) * kCentisecondsPerDay +
                     int64_t{t.hour} * 360000 + int64_t{t.minute} * 6000 + int64_t{t.second} * 100 +
                     int64_t{t.hseconds};
  // One correctly rounded division: the double nearest to the exact hundredth.
  return static_cast<double>(cs) / 100.0;
}

std::size_t SonarRecordBytes(const std::array<XtfChannel, 2>& channels) {
  std::size_t bytes = kPingHeaderBytes;
  for (const XtfChannel& c : channels) {
    bytes += kPingChanHeaderBytes + std::size_t{c.samples} * c.bytes_per_sample;
  }
  return (bytes + kRecordGranule - 1) / kRecordGranule * kRecordGranule;
}

}  // namespace xtf

double XtfQuantizeTime(double unix_time_s) {
  return xtf::UnixFromCalendar(xtf::CalendarFromUnix(unix_time_s));
}

namespace {

using namespace xtf;

void PutText(uint8_t* p, std::size_t field_len, const std::string& text, const char* field) {
  // Always NUL-terminated, so readers that treat the fields as C strings stop in it.
  if (text.size() >= field_len) {
    throw std::invalid_argument(std::string("XtfFileInfo.") + field + " = \"" + text +
                                "\" is longer than " + std::to_string(field_len - 1) +
                                " characters");
  }
  for (char ch : text) {
    if (ch < 0x20 || ch > 0x7E) {
      throw std::invalid_argument(std::string("XtfFileInfo.") + field + " = \"" + text +
                                  "\" has a character that is not printable ASCII");
    }
  }
  std::memcpy(p, text.data(), text.size());
}

void CheckFinite(double v, const std::string& field, bool non_negative) {
  if (!std::isfinite(v) || (non_negative && v < 0.0)) {
    throw std::invalid_argument(field + " = " + std::to_string(v) + " must be finite" +
                                (non_negative ? " and >= 0" : ""));
  }
}

void ValidateInfo(const XtfFileInfo& info) {
  for (std::size_t i = 0; i < 2; ++i) {
    const XtfChannel& c = info.channels[i];
    const std::string at = "XtfFileInfo.channels[" + std::to_string(i) + "].";
    const uint8_t want_type = i == 0 ? 1 : 2;
    if (c.type_of_channel != want_type) {
      throw std::invalid_argument(at + "type_of_channel = " + std::to_string(c.type_of_channel) +
                                  ", expected " + std::to_string(want_type) +
                                  (i == 0 ? " (port)" : " (starboard)"));
    }
    if (c.bytes_per_sample != 1 && c.bytes_per_sample != 2) {
      throw std::invalid_argument(at + "bytes_per_sample = " + std::to_string(c.bytes_per_sample) +
                                  ", expected 1 or 2");
    }
    if (c.samples == 0 || c.samples > (1u << 24)) {
      throw std::invalid_argument(at + "samples = " + std::to_string(c.samples) +
                                  " is outside [1, 16777216]");
    }
    CheckFinite(c.frequency_khz, at + "frequency_khz", true);
    if (c.frequency_khz > 65535.0f) {
      throw std::invalid_argument(at + "frequency_khz = " + std::to_string(c.frequency_khz) +
                                  " does not fit XTFPINGCHANHEADER.Frequency (<= 65535 kHz)");
    }
    CheckFinite(c.horizontal_beam_angle_deg, at + "horizontal_beam_angle_deg", true);
    CheckFinite(c.vertical_beam_angle_deg, at + "vertical_beam_angle_deg", true);
    CheckFinite(c.depression_deg, at + "depression_deg", false);
    const float range = static_cast<float>(c.slant_range_m);
    if (!(std::isfinite(range) && range > 0.0f)) {
      throw std::invalid_argument(at + "slant_range_m = " + std::to_string(c.slant_range_m) +
                                  " must be > 0 and fit a float");
    }
  }
  CheckFinite(info.ping_period_s, "XtfFileInfo.ping_period_s", true);
  if (info.nav_units != XtfNavUnits::kMetres && info.nav_units != XtfNavUnits::kLatLonDegrees) {
    throw std::invalid_argument("XtfFileInfo.nav_units = " +
                                std::to_string(static_cast<uint16_t>(info.nav_units)) +
                                ", expected 0 (metres) or 3 (lat/lon degrees)");
  }
}

std::string BaseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void FillFileHeader(uint8_t* h, const XtfFileInfo& info, const std::string& path) {
  PutU8(h + file::FileFormat, kFileFormat);
  PutU8(h + file::SystemType, kSystemType);
  PutText(h + file::RecordingProgramName, file::RecordingProgramNameLen, info.recording_program,
          "recording_program");
  PutText(h + file::RecordingProgramVersion, file::RecordingProgramVersionLen,
          info.recording_program_version, "recording_program_version");
  PutText(h + file::SonarName, file::SonarNameLen, info.system_name, "system_name");
  PutText(h + file::NoteString, file::NoteStringLen, info.note, "note");
  PutText(h + file::ThisFileName, file::ThisFileNameLen, BaseName(path),
          "(base name of the output path)");
  PutU16(h + file::NavUnits, static_cast<uint16_t>(info.nav_units));
  PutU16(h + file::NumberOfSonarChannels, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const XtfChannel& c = info.channels[i];
    uint8_t* ci = h + file::ChanInfo + i * kChanInfoBytes;
    PutU8(ci + chan::TypeOfChannel, c.type_of_channel);
    PutU8(ci + chan::SubChannelNumber, static_cast<uint8_t>(i));
    PutU16(ci + chan::CorrectionFlags, 1);  // slant-range imagery
    PutU16(ci + chan::UniPolar, 1);         // magnitudes, never negative
    PutU16(ci + chan::BytesPerSample, c.bytes_per_sample);
    PutU32(ci + chan::Reserved, c.samples);  // the old SamplesPerChannel, for old readers
    PutText(ci + chan::ChannelName, chan::ChannelNameLen, c.name,
            i == 0 ? "channels[0].name" : "channels[1].name");
    PutF32(ci + chan::Frequency, c.frequency_khz);
    PutF32(ci + chan::HorizBeamAngle, c.horizontal_beam_angle_deg);
    PutF32(ci + chan::TiltAngle, c.depression_deg);
    PutF32(ci + chan::BeamWidth, c.vertical_beam_angle_deg);
    PutU8(ci + chan::SampleFormat,
          c.bytes_per_sample == 1 ? kSampleFormatUint8 : kSampleFormatUint16);
  }
}

void CheckPingValue(double v, uint32_t index, const char* field, bool positive) {
  if (!std::isfinite(v) || (positive && !(v > 0.0))) {
    throw std::invalid_argument("XtfWriter::Add: ping " + std::to_string(index) + " " + field +
                                " = " + std::to_string(v) + " must be finite" +
                                (positive ? " and > 0" : ""));
  }
}

// NavUnits 3: x a longitude, y a latitude.
void CheckPingLonLat(double lon_deg, double lat_deg, uint32_t index, const char* x_field, const char* y_field) {
  if (!(std::abs(lon_deg) <= 180.0)) {
    throw std::invalid_argument("XtfWriter::Add: ping " + std::to_string(index) + " " + x_field + " = " +
                                std::to_string(lon_deg) + " is not a longitude in [-180, 180] (NavUnits 3)");
  }
  if (!(std::abs(lat_deg) <= 90.0)) {
    throw std::invalid_argument("XtfWriter::Add: ping " + std::to_string(index) + " " + y_field + " = " +
                                std::to_string(lat_deg) + " is not a latitude in [-90, 90] (NavUnits 3)");
  }
}

}  // namespace

XtfWriter::XtfWriter(const std::string& path, const XtfFileInfo& info) : path_(path), info_(info) {
  ValidateInfo(info_);
  std::vector<uint8_t> header(kFileHeaderBytes, 0);
  FillFileHeader(header.data(), info_, path_);
  record_.assign(SonarRecordBytes(info_.channels), 0);
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("XtfWriter: cannot create " + path_ + ": " + std::strerror(errno));
  }
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size()) {
    write_failed_ = true;
  }
}

XtfWriter::~XtfWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void XtfWriter::Add(const XtfPing& p) {
  if (file_ == nullptr) throw std::runtime_error("XtfWriter::Add: " + path_ + " is closed");
  const uint32_t k = pings_;
  const std::vector<uint16_t>* sides[2] = {&p.port, &p.starboard};
  for (std::size_t i = 0; i < 2; ++i) {
    const XtfChannel& c = info_.channels[i];
    const char* side = i == 0 ? "port" : "starboard";
    if (sides[i]->size() != c.samples) {
      throw std::invalid_argument("XtfWriter::Add: ping " + std::to_string(k) + " (ping_number " +
                                  std::to_string(p.ping_number) + ") " + side + " has " +
                                  std::to_string(sides[i]->size()) + " samples, the channel " +
                                  std::to_string(c.samples));
    }
    const uint32_t max_value = c.bytes_per_sample == 1 ? 0xFFu : 0xFFFFu;
    for (std::size_t j = 0; j < sides[i]->size(); ++j) {
      if ((*sides[i])[j] > max_value) {
        throw std::invalid_argument("XtfWriter::Add: ping " + std::to_string(k) + " (ping_number " +
                                    std::to_string(p.ping_number) + ") " + side + "[" +
                                    std::to_string(j) + "] = " + std::to_string((*sides[i])[j]) +
                                    " does not fit bytes_per_sample " +
                                    std::to_string(c.bytes_per_sample));
      }
    }
  }
  CheckPingValue(p.sensor_x, k, "sensor_x", false);
  CheckPingValue(p.sensor_y, k, "sensor_y", false);
  CheckPingValue(p.ship_x, k, "ship_x", false);
  CheckPingValue(p.ship_y, k, "ship_y", false);
  if (info_.nav_units == XtfNavUnits::kLatLonDegrees) {
    CheckPingLonLat(p.sensor_x, p.sensor_y, k, "sensor_x", "sensor_y");
    CheckPingLonLat(p.ship_x, p.ship_y, k, "ship_x", "ship_y");
  }
  CheckPingValue(p.heading_deg, k, "heading_deg", false);
  CheckPingValue(p.pitch_deg, k, "pitch_deg", false);
  CheckPingValue(p.roll_deg, k, "roll_deg", false);
  CheckPingValue(p.altitude_m, k, "altitude_m", false);
  CheckPingValue(p.sensor_depth_m, k, "sensor_depth_m", false);
  CheckPingValue(p.speed_knots, k, "speed_knots", false);
  CheckPingValue(p.sound_velocity_mps, k, "sound_velocity_mps", true);
  const CalendarTime t = CalendarFromUnix(p.unix_time_s);

  uint8_t* r = record_.data();
  std::fill(record_.begin(), record_.end(), uint8_t{0});
  PutU16(r + ping::MagicNumber, kMagicNumber);
  PutU8(r + ping::HeaderType, kHeaderTypeSonar);
  PutU16(r + ping::NumChansToFollow, 2);
  PutU32(r + ping::NumBytesThisRecord, static_cast<uint32_t>(record_.size()));
  PutU16(r + ping::Year, t.year);
  PutU8(r + ping::Month, t.month);
  PutU8(r + ping::Day, t.day);
  PutU8(r + ping::Hour, t.hour);
  PutU8(r + ping::Minute, t.minute);
  PutU8(r + ping::Second, t.second);
  PutU8(r + ping::HSeconds, t.hseconds);
  PutU16(r + ping::JulianDay, t.julian_day);
  PutU32(r + ping::PingNumber, p.ping_number);
  const float half_sound_velocity_mps = p.sound_velocity_mps * 0.5f;
  PutF32(r + ping::SoundVelocity, half_sound_velocity_mps);
  PutF32(r + ping::ComputedSoundVelocity, p.sound_velocity_mps);
  PutF64(r + ping::ShipYcoordinate, p.ship_y);
  PutF64(r + ping::ShipXcoordinate, p.ship_x);
  PutU8(r + ping::FixTimeHour, t.hour);
  PutU8(r + ping::FixTimeMinute, t.minute);
  PutU8(r + ping::FixTimeSecond, t.second);
  PutU8(r + ping::FixTimeHsecond, t.hseconds);
  PutF32(r + ping::SensorSpeed, p.speed_knots);
  PutF64(r + ping::SensorYcoordinate, p.sensor_y);
  PutF64(r + ping::SensorXcoordinate, p.sensor_x);
  PutF32(r + ping::SensorDepth, p.sensor_depth_m);
  PutF32(r + ping::SensorPrimaryAltitude, p.altitude_m);
  PutF32(r + ping::SensorPitch, p.pitch_deg);
  PutF32(r + ping::SensorRoll, p.roll_deg);
  PutF32(r + ping::SensorHeading, p.heading_deg);

  std::size_t at = kPingHeaderBytes;
  for (std::size_t i = 0; i < 2; ++i) {
    const XtfChannel& c = info_.channels[i];
    uint8_t* h = r + at;
    const float range_m = static_cast<float>(c.slant_range_m);
    const double altitude_m = p.altitude_m;
    const double ground_m = altitude_m >= 0.0 && altitude_m < range_m
                                ? std::sqrt(double{range_m} * range_m - altitude_m * altitude_m)
                                : 0.0;
    PutU16(h + pchan::ChannelNumber, static_cast<uint16_t>(i));
    PutF32(h + pchan::SlantRange, range_m);
    PutF32(h + pchan::GroundRange, static_cast<float>(ground_m));
    PutF32(h + pchan::TimeDuration,
           static_cast<float>(double{range_m} / double{half_sound_velocity_mps}));
    PutF32(h + pchan::SecondsPerPing, info_.ping_period_s);
    PutU16(h + pchan::Frequency, static_cast<uint16_t>(std::lround(c.frequency_khz)));
    PutU32(h + pchan::NumSamples, c.samples);
    at += kPingChanHeaderBytes;
    const std::vector<uint16_t>& s = *sides[i];
    if (c.bytes_per_sample == 1) {
      for (uint16_t v : s) r[at++] = static_cast<uint8_t>(v);
    } else {
      for (uint16_t v : s) {
        PutU16(r + at, v);
        at += 2;
      }
    }
  }
  if (std::fwrite(record_.data(), 1, record_.size(), file_) != record_.size()) {
    write_failed_ = true;
    throw std::runtime_error("XtfWriter::Add: writing ping " + std::to_string(k) + " to " + path_ +
                             " failed: " + std::strerror(errno));
  }
  ++pings_;
}

void XtfWriter::Close() {
  if (file_ == nullptr) return;
  const bool flush_failed = std::fflush(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (write_failed_ || flush_failed || close_failed) {
    throw std::runtime_error("XtfWriter::Close: writing " + path_ + " failed");
  }
}

}  // namespace bathyray
