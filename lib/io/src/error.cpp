#include "handeye/io/error.h"

#include <utility>

namespace handeye::io {
namespace {

std::string Compose(const std::string& file, const std::string& sample_id,
                    const std::string& what) {
  std::string out = file;
  if (!sample_id.empty()) out += " (sample " + sample_id + ")";
  return out + ": " + what;
}

}  // namespace

IoError::IoError(std::string file, std::string sample_id, std::string what)
    : std::runtime_error(Compose(file, sample_id, what)),
      file_(std::move(file)),
      sample_id_(std::move(sample_id)),
      reason_(std::move(what)) {}

}  // namespace handeye::io
