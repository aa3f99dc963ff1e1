// Units of the console: field units as console.proto names them ("m", "rad", "mps", ...)
// and the unit a person reads. Angles are shown in degrees and sent in radians.
const DISPLAY = {
  rad: { label: 'deg', scale: 180 / Math.PI },
  radps: { label: 'deg/s', scale: 180 / Math.PI },
  mps: { label: 'm/s', scale: 1 },
  mps2: { label: 'm/s²', scale: 1 },
  pa: { label: 'Pa', scale: 1 },
};

// The unit a field name carries as its suffix (depth_m, yaw_rad, speed_mps).
const SUFFIXES = ['radps', 'mps2', 'mps', 'rad', 'rpm', 'pa', 'hz', 'deg', 'm', 's', 'v'];

export function unitFromName(name) {
  const lower = String(name).toLowerCase();
  for (const suffix of SUFFIXES) {
    if (lower.endsWith(`_${suffix}`)) {
      return suffix === 'v' ? 'V' : suffix;
    }
  }
  return '';
}

// The name without its unit suffix (heading_rad -> heading), for labels that show the unit.
export function stripUnit(name) {
  const unit = unitFromName(name);
  return unit ? String(name).slice(0, -(unit.length + 1)) : String(name);
}

export function displayUnit(unit) {
  const d = DISPLAY[unit];
  return d ? d.label : unit;
}

export function toDisplay(value, unit) {
  const d = DISPLAY[unit];
  return d ? value * d.scale : value;
}

export function fromDisplay(value, unit) {
  const d = DISPLAY[unit];
  return d ? value / d.scale : value;
}

export function isAngle(unit) {
  return unit === 'rad' || unit === 'radps';
}

// A number with about four significant digits; '—' for missing or NaN.
export function formatNumber(value) {
  if (value === undefined || value === null || Number.isNaN(value)) {
    return '—';
  }
  const magnitude = Math.abs(value);
  if (Number.isInteger(value) && magnitude < 1e6) {
    return String(value);
  }
  if (magnitude !== 0 && (magnitude >= 1e6 || magnitude < 1e-3)) {
    return value.toExponential(2);
  }
  const digits = magnitude >= 1000 ? 0 : magnitude >= 100 ? 1 : magnitude >= 10 ? 2 : 3;
  return value.toFixed(digits);
}
