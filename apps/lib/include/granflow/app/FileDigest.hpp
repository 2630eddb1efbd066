#pragma once
// What an input file was, for a result to name: its size and FNV-1a 64-bit digest, so a run can
// be matched to the DEM, polygon or profile it read (not a security hash). An ESRI shapefile is
// digested with its sidecars (.shx, .dbf, .prj, in that order), which hold its index, attributes
// and CRS.
#include <filesystem>
#include <string>

namespace granflow::app {

/// "fnv1a64:<16 hex digits>, <bytes> bytes" (for a shapefile, over the .shp and its sidecars).
/// Throws InputError if the file cannot be read.
std::string fileDigest(const std::filesystem::path& file);

}  // namespace granflow::app
