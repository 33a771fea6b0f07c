// formats/h5_internal.h -- internal to the HDF5 wrapper (h5.cpp, h5_object.cpp, h5_dataset.cpp).
#pragma once

#include <string>

#include <hdf5.h>

namespace formats::h5 {

// "int64", "float64", "variable-length string", ...: an HDF5 type in words, for messages.
std::string describe_type(hid_t t);

}  // namespace formats::h5
