#pragma once
// Damaging an HDF5 file in place, as a disk or a hand edit would: for the malformed-checkpoint tests.
#include <catch2/catch.hpp>

#include <filesystem>
#include <hdf5.h>
#include <string>

namespace granflow::test {

// Overwrites element `index` (row-major) of a dataset in place, as a damaged file would hold.
inline void overwrite(const std::filesystem::path& file, const std::string& dataset, hsize_t index, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[4] = {1, 1, 1, 1}, at[4] = {0, 0, 0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  for (int k = rank - 1; k >= 0; --k) {
    at[k] = index % dims[k];
    index /= dims[k];
  }
  H5Sselect_elements(space, H5S_SELECT_SET, 1, at);
  const hsize_t one = 1;
  const hid_t mem = H5Screate_simple(1, &one, nullptr);
  REQUIRE(H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &value) >= 0);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

}  // namespace granflow::test
