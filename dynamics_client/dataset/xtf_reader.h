// Strict reader for the XTF files XtfWriter makes (layout and conventions in
// xtf_writer.h). It is a test and audit tool, not a general XTF importer: anything
// the writer would not have produced is an error, including other packet types,
// other channel counts, non-zero reserved or padding bytes, a NumBytesThisRecord
// that is not a multiple of 64 or not the size of what follows, calendar fields that
// are not a valid UTC date or disagree with JulianDay, and a slant range, ping
// period or sample count that changes between pings.
#pragma once

#include <string>
#include <vector>

#include "dynamics_client/dataset/xtf_writer.h"

namespace bathyray {

struct XtfFile {
  // channels[i].slant_range_m and ping_period_s come from the pings (the file header
  // has no field for them); with no pings they are 0.
  XtfFileInfo info;
  std::string this_file_name;  // XTFFILEHEADER.ThisFileName
  // unix_time_s is XtfQuantizeTime of the time written; everything else is exact.
  std::vector<XtfPing> pings;
};

// Throws std::runtime_error when the file cannot be read or breaks the layout; the
// message names the file, the absolute byte offset, the record (ping k) and field,
// and the expected and found values.
XtfFile ReadXtf(const std::string& path);

}  // namespace bathyray
