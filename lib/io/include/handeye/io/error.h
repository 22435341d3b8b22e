// The one exception type of the io layer. Every file problem (missing, unreadable, malformed,
// non-finite, non-orthonormal, duplicate or unpaired ids) is an IoError whose what() names the file,
// the sample id when there is one, and what is wrong:
//   "data/pose_fPe_3.yaml (sample 3): expected 6 numbers under 'data', found 5"
#pragma once

#include <stdexcept>
#include <string>

namespace handeye::io {

class IoError : public std::runtime_error {
 public:
  // `file` is the path as the caller gave it; `sample_id` may be empty.
  IoError(std::string file, std::string sample_id, std::string what);

  const std::string& file() const { return file_; }
  const std::string& sample_id() const { return sample_id_; }
  const std::string& reason() const { return reason_; }  // the message without the file prefix

 private:
  std::string file_;
  std::string sample_id_;
  std::string reason_;
};

}  // namespace handeye::io
