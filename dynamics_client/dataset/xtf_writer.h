// Side-scan pings as an XTF file (eXtended Triton Format, Triton Imaging rev. 35 and
// later; the X41 SampleFormat byte is filled in too). The file is the 1024-byte
// XTFFILEHEADER (two CHANINFO records used: port = channel 0, starboard = channel 1;
// NavUnits 0 = metres or 3 = lat/lon degrees, XtfFileInfo.nav_units) followed by one XTF_HEADER_SONAR packet per ping:
//   XTFPINGHEADER (256 bytes) | XTFPINGCHANHEADER port (64) | port samples |
//   XTFPINGCHANHEADER starboard (64) | starboard samples | zeros to a multiple of 64,
// NumBytesThisRecord being that padded total. Samples are unsigned, 1 or 2 bytes,
// little-endian, index 0 at the transducer and the last one at slant_range_m.
//
// Layout sources: pyxtf's ctypes structures (oysstu/pyxtf, pyxtf/xtf_ctypes.py,
// written from the rev. 35/X41 document) give every offset below; Triton's XTF.H of
// 1998 (field comments: units, "SoundVelocity: round trip, defaults to 750") and
// MB-System's mbr_xtfb1624.c (dwcaress/MB-System, which reads the sonar packet field by
// field) agree on every field they have; the differences are later revisions'
// reuse of their reserved bytes: ping header 24..27 (then CurrentLineID + a 16-bit
// EventNumber, now a 32-bit EventNumber), file header 170..177 (now the snippet,
// forward-look, echo-strength and interferometry counts), and fields added in
// reserved tails (FixTimeHsecond, NavFixMilliseconds.., BeamsPerArray, SampleFormat).
// Of those the writer sets only FixTimeHsecond and SampleFormat; the rest stay 0.
//
// Conventions written (the reader expects exactly these):
//   time      Year..HSeconds in UTC, rounded to the nearest 0.01 s (the ping header
//             has no finer field), JulianDay = day of the year, 1 = 1 January;
//             FixTime* = the same time (the navigation is sampled at the ping).
//   nav       NavUnits 0: SensorXcoordinate = easting, SensorYcoordinate = northing
//             (metres); NavUnits 3: SensorXcoordinate = longitude, SensorYcoordinate
//             = latitude (degrees, WGS 84); Ship{X,Y}coordinate likewise; doubles,
//             written bit for bit.
//   attitude  SensorHeading / SensorPitch (nose up +) / SensorRoll (starboard down +)
//             in degrees, SensorPrimaryAltitude and SensorDepth in metres,
//             SensorSpeed in knots; floats, written bit for bit.
//   sound     SoundVelocity = c/2 (XTF's "750" convention, so TimeDuration =
//             SlantRange / SoundVelocity is the two-way time), ComputedSoundVelocity
//             = c. Halving and doubling a float is exact, so c comes back bit for bit.
//   frequency CHANINFO.Frequency = frequency_khz (float, exact); the ping channel
//             header's 16-bit Frequency = the same rounded to whole kHz.
// Everything not listed is zero, as the format asks for unused fields.
//
// Not thread safe; one writer per file. Throws std::invalid_argument for bad input
// (message names the field and the value) and std::runtime_error for I/O failures.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace bathyray {

struct XtfChannel {                   // one per side: port is channel 0, starboard channel 1
  std::string name;                   // CHANINFO.ChannelName, at most 15 ASCII characters
  uint8_t type_of_channel = 0;        // CHANINFO.TypeOfChannel: 1 port, 2 starboard
  uint8_t bytes_per_sample = 1;       // 1 or 2
  uint32_t samples = 0;               // per ping, > 0
  float frequency_khz = 0.0f;         // CHANINFO.Frequency
  float horizontal_beam_angle_deg = 0.0f;  // CHANINFO.HorizBeamAngle (along-track width)
  float vertical_beam_angle_deg = 0.0f;    // CHANINFO.BeamWidth (3 dB, across track)
  float depression_deg = 0.0f;             // CHANINFO.TiltAngle (below horizontal)
  double slant_range_m = 0.0;         // range of the last sample; stored as float
                                      // (XTFPINGCHANHEADER.SlantRange of every ping)
};

// XTFFILEHEADER.NavUnits: what the ping headers' X/Y coordinates hold.
enum class XtfNavUnits : uint16_t {
  kMetres = 0,          // X easting, Y northing, metres
  kLatLonDegrees = 3,   // X longitude in [-180, 180], Y latitude in [-90, 90], degrees
};

struct XtfFileInfo {
  std::string system_name;            // SonarName, at most 15 ASCII characters
  std::string recording_program;      // RecordingProgramName, at most 7
  std::string note;                   // NoteString, at most 63
  std::array<XtfChannel, 2> channels;
  std::string recording_program_version;  // RecordingProgramVersion, at most 7
  float ping_period_s = 0.0f;         // XTFPINGCHANHEADER.SecondsPerPing, 0 = not given
  XtfNavUnits nav_units = XtfNavUnits::kMetres;  // NavUnits; the pings' X/Y follow it
};

struct XtfPing {
  uint32_t ping_number = 0;
  double unix_time_s = 0.0;           // UTC; stored as Year..HSeconds and JulianDay
  // SensorX/Ycoordinate and ShipX/Ycoordinate, in XtfFileInfo.nav_units: easting and
  // northing (m), or longitude and latitude (deg).
  double sensor_x = 0.0, sensor_y = 0.0;
  double ship_x = 0.0, ship_y = 0.0;
  float heading_deg = 0.0f, pitch_deg = 0.0f, roll_deg = 0.0f, altitude_m = 0.0f,
        sensor_depth_m = 0.0f, speed_knots = 0.0f, sound_velocity_mps = 0.0f;
  std::vector<uint16_t> port, starboard;  // samples, index 0 at the transducer
};

// Byte layout of the three records, offsets from the start of each record.
namespace xtf {

inline constexpr std::size_t kFileHeaderBytes = 1024;
inline constexpr std::size_t kChanInfoBytes = 128;
inline constexpr std::size_t kChanInfoCount = 6;
inline constexpr std::size_t kPingHeaderBytes = 256;
inline constexpr std::size_t kPingChanHeaderBytes = 64;
inline constexpr std::size_t kRecordGranule = 64;
inline constexpr uint8_t kFileFormat = 0x7B;  // FMT_XTF 123
inline constexpr uint8_t kSystemType = 1;
inline constexpr uint16_t kMagicNumber = 0xFACE;
inline constexpr uint8_t kHeaderTypeSonar = 0;  // XTF_HEADER_SONAR
inline constexpr uint8_t kSampleFormatUint16 = 3;  // X41 SampleFormat: 2-byte integer
inline constexpr uint8_t kSampleFormatUint8 = 8;   // X41 SampleFormat: 1-byte integer

namespace file {  // XTFFILEHEADER
inline constexpr std::size_t FileFormat = 0, SystemType = 1, RecordingProgramName = 2,
    RecordingProgramVersion = 10, SonarName = 18, SonarType = 34, NoteString = 36,
    ThisFileName = 100, NavUnits = 164, NumberOfSonarChannels = 166,
    NumberOfBathymetryChannels = 168, NumberOfSnippetChannels = 170,
    NumberOfForwardLookArrays = 171, NumberOfEchoStrengthChannels = 172,
    NumberOfInterferometryChannels = 174, Reserved1 = 175, Reserved2 = 176,
    ReferencePointHeight = 178, ProjectionType = 182, SpheriodType = 194,
    NavigationLatency = 204, OriginY = 208, OriginX = 212, NavOffsetY = 216,
    MRUOffsetRoll = 252, ChanInfo = 256;
inline constexpr std::size_t RecordingProgramNameLen = 8, RecordingProgramVersionLen = 8,
    SonarNameLen = 16, NoteStringLen = 64, ThisFileNameLen = 64;
static_assert(SonarName + SonarNameLen == SonarType);
static_assert(ThisFileName + ThisFileNameLen == NavUnits);
static_assert(SpheriodType + 10 == NavigationLatency);
static_assert(MRUOffsetRoll + 4 == ChanInfo);
static_assert(ChanInfo + kChanInfoCount * kChanInfoBytes == kFileHeaderBytes);
}  // namespace file

namespace chan {  // CHANINFO, 128 bytes each from file::ChanInfo
inline constexpr std::size_t TypeOfChannel = 0, SubChannelNumber = 1, CorrectionFlags = 2,
    UniPolar = 4, BytesPerSample = 6, Reserved = 8, ChannelName = 12, VoltScale = 28,
    Frequency = 32, HorizBeamAngle = 36, TiltAngle = 40, BeamWidth = 44, OffsetX = 48,
    OffsetRoll = 68, BeamsPerArray = 72, SampleFormat = 74, ReservedArea2 = 75;
inline constexpr std::size_t ChannelNameLen = 16, ReservedArea2Len = 53;
static_assert(ChannelName + ChannelNameLen == VoltScale);
static_assert(OffsetX + 6 * 4 == BeamsPerArray);
static_assert(ReservedArea2 + ReservedArea2Len == kChanInfoBytes);
}  // namespace chan

namespace ping {  // XTFPINGHEADER
inline constexpr std::size_t MagicNumber = 0, HeaderType = 2, SubChannelNumber = 3,
    NumChansToFollow = 4, Reserved1 = 6, NumBytesThisRecord = 10, Year = 14, Month = 16,
    Day = 17, Hour = 18, Minute = 19, Second = 20, HSeconds = 21, JulianDay = 22,
    EventNumber = 24, PingNumber = 28, SoundVelocity = 32, OceanTide = 36, Reserved2 = 40,
    ConductivityFreq = 44, ComputedSoundVelocity = 72, MagX = 76, AuxVal1 = 88,
    SpeedLog = 112, Turbidity = 116, ShipSpeed = 120, ShipGyro = 124,
    ShipYcoordinate = 128, ShipXcoordinate = 136, ShipAltitude = 144, ShipDepth = 146,
    FixTimeHour = 148, FixTimeMinute = 149, FixTimeSecond = 150, FixTimeHsecond = 151,
    SensorSpeed = 152, KP = 156, SensorYcoordinate = 160, SensorXcoordinate = 168,
    SonarStatus = 176, RangeToFish = 178, BearingToFish = 180, CableOut = 182,
    Layback = 184, CableTension = 188, SensorDepth = 192, SensorPrimaryAltitude = 196,
    SensorAuxAltitude = 200, SensorPitch = 204, SensorRoll = 208, SensorHeading = 212,
    Heave = 216, Yaw = 220, AttitudeTimeTag = 224, DOT = 228, NavFixMilliseconds = 232,
    ComputerClockHour = 236, FishPositionDeltaX = 240, FishPositionDeltaY = 242,
    FishPositionErrorCode = 244, OptionalOffset = 245, CableOutHundredths = 249,
    ReservedSpace2 = 250;
static_assert(NumBytesThisRecord + 4 == Year);
static_assert(ConductivityFreq + 7 * 4 == ComputedSoundVelocity);
static_assert(AuxVal1 + 6 * 4 == SpeedLog);
static_assert(ShipGyro + 4 == ShipYcoordinate && ShipXcoordinate + 8 == ShipAltitude);
static_assert(SensorXcoordinate + 8 == SonarStatus);
static_assert(OptionalOffset + 4 == CableOutHundredths);
static_assert(ReservedSpace2 + 6 == kPingHeaderBytes);
}  // namespace ping

namespace pchan {  // XTFPINGCHANHEADER
inline constexpr std::size_t ChannelNumber = 0, DownsampleMethod = 2, SlantRange = 4,
    GroundRange = 8, TimeDelay = 12, TimeDuration = 16, SecondsPerPing = 20,
    ProcessingFlags = 24, Frequency = 26, InitialGainCode = 28, GainCode = 30,
    BandWidth = 32, ContactNumber = 34, ContactClassification = 38, ContactSubNumber = 40,
    ContactType = 41, NumSamples = 42, MillivoltScale = 46, ContactTimeOffTrack = 48,
    ContactCloseNumber = 52, Reserved2 = 53, FixedVSOP = 54, Weight = 58,
    ReservedSpace = 60;
static_assert(SecondsPerPing + 4 == ProcessingFlags);
static_assert(NumSamples + 4 == MillivoltScale);
static_assert(ReservedSpace + 4 == kPingChanHeaderBytes);
}  // namespace pchan

// Little-endian field access into a byte buffer, independent of the host's order and
// of struct padding.
inline void PutU8(uint8_t* p, uint8_t v) { p[0] = v; }
inline void PutU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void PutU32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void PutU64(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void PutF32(uint8_t* p, float v) { PutU32(p, std::bit_cast<uint32_t>(v)); }
inline void PutF64(uint8_t* p, double v) { PutU64(p, std::bit_cast<uint64_t>(v)); }
inline uint16_t GetU16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline uint32_t GetU32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline uint64_t GetU64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline float GetF32(const uint8_t* p) { return std::bit_cast<float>(GetU32(p)); }
inline double GetF64(const uint8_t* p) { return std::bit_cast<double>(GetU64(p)); }

// The UTC calendar fields of one ping time.
struct CalendarTime {
  uint16_t year = 0;
  uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0, hseconds = 0;
  uint16_t julian_day = 0;  // day of the year, 1 = 1 January
};

// Rounds to the nearest hundredth of a second and splits into UTC fields. Throws
// std::invalid_argument unless 0 <= unix_time_s < 253402300800 (year 10000).
CalendarTime CalendarFromUnix(double unix_time_s);
// Inverse for valid fields: the double nearest to the exact hundredth.
double UnixFromCalendar(const CalendarTime& t);
// Days in a month (1..12) of a Gregorian year; day of the year (1-based).
int DaysInMonth(int year, int month);
int DayOfYear(int year, int month, int day);

// Size of one sonar packet: header, two channel headers and samples, padded to 64.
std::size_t SonarRecordBytes(const std::array<XtfChannel, 2>& channels);

}  // namespace xtf

// What the reader returns for a ping written with this time: the time rounded to
// the nearest 0.01 s.
double XtfQuantizeTime(double unix_time_s);

class XtfWriter {
 public:
  // Opens (truncates) path and writes the file header; ThisFileName gets the base
  // name of path. Throws std::invalid_argument when info is invalid (strings too long
  // or not printable ASCII, channel 0 not port (1) or channel 1 not starboard (2),
  // bytes_per_sample not 1 or 2, samples 0, non-finite or negative angles/ranges,
  // frequency above 65535 kHz) and std::runtime_error when the file cannot be created.
  XtfWriter(const std::string& path, const XtfFileInfo& info);
  ~XtfWriter();
  XtfWriter(const XtfWriter&) = delete;
  XtfWriter& operator=(const XtfWriter&) = delete;

  // Appends one ping. Throws std::invalid_argument when a side has the wrong number
  // of samples, a sample does not fit bytes_per_sample (naming ping and index), the
  // time is out of range, a value is not finite or, with NavUnits 3, a longitude is
  // outside [-180, 180] or a latitude outside [-90, 90]; std::runtime_error when writing
  // fails or the writer is closed. A rejected ping writes nothing.
  void Add(const XtfPing& ping);

  // Flushes and closes; throws std::runtime_error if any write failed. Idempotent.
  void Close();

  uint32_t pings() const { return pings_; }

 private:
  std::string path_;
  XtfFileInfo info_;
  std::FILE* file_ = nullptr;
  std::vector<uint8_t> record_;  // one packet, reused for every ping
  uint32_t pings_ = 0;
  bool write_failed_ = false;
};

}  // namespace bathyray
