// libheliadapt_matio.so: the MAT 5 writer over libmatio (design/matio_plugin.h). libmatio is
// used rather than a hand-written MAT writer: the format is MATLAB's own, with its tags,
// padding and header rules, and matio is the maintained implementation Octave and SciPy users
// rely on.
#include "design/matio_plugin.h"

#include <matio.h>

#include <cstdio>
#include <string>

namespace {

int Fail(char* error, size_t error_size, const std::string& message) {
  if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "%s", message.c_str());
  return 1;
}

}  // namespace

extern "C" int heliadapt_matio_write(const char* path, const HeliadaptMatVariable* variables, size_t count,
                                     char* error, size_t error_size) {
  mat_t* mat = Mat_CreateVer(path, nullptr, MAT_FT_MAT5);
  if (mat == nullptr) return Fail(error, error_size, std::string("cannot create the MAT file ") + path);
  for (size_t i = 0; i < count; ++i) {
    const HeliadaptMatVariable& v = variables[i];
    size_t dims[2] = {v.rows, v.cols};
    matvar_t* var = nullptr;
    if (v.text != nullptr) {
      dims[0] = 1;
      dims[1] = v.text_size;
      var = Mat_VarCreate(v.name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(v.text), 0);
    } else {
      var = Mat_VarCreate(v.name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v.values), 0);
    }
    if (var == nullptr) {
      Mat_Close(mat);
      return Fail(error, error_size, std::string("cannot create MAT variable ") + v.name);
    }
    const int status = Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
    if (status != 0) {
      Mat_Close(mat);
      return Fail(error, error_size, std::string("cannot write MAT variable ") + v.name + " to " + path);
    }
  }
  if (Mat_Close(mat) != 0) return Fail(error, error_size, std::string("cannot finish the MAT file ") + path);
  return 0;
}
