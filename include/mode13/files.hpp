#pragma once
// mode13/files.hpp — reading and writing whole files, with the messages users are owed.
//   read_file             LoadError "PATH: cannot read: reason" (missing, a directory,
//                         unreadable).
//   write_file_atomically writes a temporary file beside PATH and renames it into place,
//                         so a failure leaves neither a half-written target nor the
//                         temporary; IoError "PATH: cannot write: reason".
#include <stdexcept>
#include <string>

#include "mode13/mesh_data.hpp"  // LoadError

namespace mode13 {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string read_file(const std::string& path);

void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace mode13
