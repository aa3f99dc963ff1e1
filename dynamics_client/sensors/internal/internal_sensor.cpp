#include "dynamics_client/sensors/internal/internal_sensor.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "dynamics_client/sensors/internal/reading_csv.h"
#include "dynamics_client/sensors/internal/spec_check.h"

namespace bathyray {

void InternalSensor::Rays(const TrueMotion&, std::vector<Ray_W>* rays) const { rays->clear(); }

int InternalSensor::ColumnIndex(std::string_view column) const {
  const std::string_view header = CsvHeader();
  int index = 0;
  size_t begin = 0;
  while (begin <= header.size()) {
    size_t end = header.find(',', begin);
    if (end == std::string_view::npos) end = header.size();
    if (header.substr(begin, end - begin) == column) return index;
    ++index;
    begin = end + 1;
  }
  return -1;
}

namespace {

// Sensors whose Sample takes ranges along rays, with a vector (contact) or fixed array
// (DVL) of rays.
template <class S>
concept HasRayVector = requires(const S& s, const TrueMotion& m, std::vector<Ray_W>* r) {
  s.Rays(m, r);
};
template <class S>
concept HasBeamArray = requires(const S& s, const TrueMotion& m,
                                std::array<Ray_W, DvlSensor::kBeams>* b) { s.Beams(m, b); };

template <class Sensor, class Reading>
class Adapter final : public InternalSensor {
 public:
  template <class Spec>
  Adapter(const Spec& spec, uint64_t seed, std::string_view header)
      : sensor_(spec, seed), header_(header) {}

  std::string_view CsvHeader() const override { return header_; }

  bool NeedsRays() const override { return HasRayVector<Sensor> || HasBeamArray<Sensor>; }

  void Rays(const TrueMotion& motion, std::vector<Ray_W>* rays) const override {
    if constexpr (HasRayVector<Sensor>) {
      sensor_.Rays(motion, rays);
    } else if constexpr (HasBeamArray<Sensor>) {
      std::array<Ray_W, DvlSensor::kBeams> beams;
      sensor_.Beams(motion, &beams);
      rays->assign(beams.begin(), beams.end());
    } else {
      rays->clear();
    }
  }

  bool Sample(const TrueMotion& motion, std::span<const std::optional<double>> ranges_m,
              CsvWriter* csv) override {
    bool valid = false;
    if constexpr (HasRayVector<Sensor> || HasBeamArray<Sensor>) {
      valid = sensor_.Sample(motion, ranges_m, &reading_);
    } else {
      if (!ranges_m.empty()) {
        throw std::invalid_argument("sensor without rays given " +
                                    std::to_string(ranges_m.size()) + " ranges");
      }
      valid = sensor_.Sample(motion, &reading_);
    }
    ToCsvRow(reading_, &last_row_);
    if (csv != nullptr) WriteCsvRow(last_row_, csv);
    return valid;
  }

  void ForceDropout(bool on) override { sensor_.ForceDropout(on); }
  void ForceStuck(bool on) override { sensor_.ForceStuck(on); }

 private:
  Sensor sensor_;
  Reading reading_;
  std::string_view header_;
};

std::unique_ptr<InternalSensor> Make(const v1::SensorConfig& config, uint64_t seed) {
  switch (config.spec_case()) {
    case v1::SensorConfig::kImu:
      return std::make_unique<Adapter<ImuSensor, ImuReading>>(config.imu(), seed, kImuCsvHeader);
    case v1::SensorConfig::kInclinometer:
      return std::make_unique<Adapter<InclinometerSensor, InclinometerReading>>(
          config.inclinometer(), seed, kInclinometerCsvHeader);
    case v1::SensorConfig::kCompass:
      return std::make_unique<Adapter<CompassSensor, CompassReading>>(config.compass(), seed,
                                                                       kCompassCsvHeader);
    case v1::SensorConfig::kAhrs:
      return std::make_unique<Adapter<AhrsSensor, AhrsReading>>(config.ahrs(), seed,
                                                                 kAhrsCsvHeader);
    case v1::SensorConfig::kPressureDepth:
      return std::make_unique<Adapter<PressureDepthSensor, PressureDepthReading>>(
          config.pressure_depth(), seed,
          config.pressure_depth().output() == v1::PressureDepthSpec::PRESSURE_PA
              ? kPressureCsvHeader
              : kDepthCsvHeader);
    case v1::SensorConfig::kVelocimeter:
      return std::make_unique<Adapter<VelocimeterSensor, VelocimeterReading>>(
          config.velocimeter(), seed, kVelocimeterCsvHeader);
    case v1::SensorConfig::kDvl:
      return std::make_unique<Adapter<DvlSensor, DvlReading>>(config.dvl(), seed, kDvlCsvHeader);
    case v1::SensorConfig::kGps:
      return std::make_unique<Adapter<GpsSensor, GpsReading>>(config.gps(), seed, kGpsCsvHeader);
    case v1::SensorConfig::kContact:
      return std::make_unique<Adapter<ContactSensor, ContactReading>>(config.contact(), seed,
                                                                       kContactCsvHeader);
    default:
      break;
  }
  throw std::invalid_argument("is not an internal sensor kind");
}

}  // namespace

bool IsInternalSensor(const v1::SensorConfig& config) {
  switch (config.spec_case()) {
    case v1::SensorConfig::kImu:
    case v1::SensorConfig::kInclinometer:
    case v1::SensorConfig::kCompass:
    case v1::SensorConfig::kAhrs:
    case v1::SensorConfig::kPressureDepth:
    case v1::SensorConfig::kVelocimeter:
    case v1::SensorConfig::kDvl:
    case v1::SensorConfig::kGps:
    case v1::SensorConfig::kContact:
      return true;
    default:
      return false;
  }
}

std::unique_ptr<InternalSensor> MakeInternalSensor(const v1::SensorConfig& config,
                                                   uint64_t seed) {
  const std::string prefix = "sensor '" + config.name() + "': ";
  RequirePositive(config.rate_hz(), prefix + "rate_hz", internal_sensors::kSpecCheck);
  try {
    return Make(config, seed);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(prefix + error.what());
  }
}

}  // namespace bathyray
