#include "output_folder.h"

#include <unistd.h>
#include <filesystem>

#include "src/errors.h"

namespace fs = std::filesystem;

namespace chopper {

StagingFolder::StagingFolder(const std::string& final_dir, bool overwrite)
    : final_(fs::path(final_dir).lexically_normal().string()), overwrite_(overwrite) {
  if (!final_.empty() && final_.back() == '/') final_.pop_back();
  if (final_.empty()) throw InputError("-o: empty output folder name");
  std::error_code ec;
  if (fs::exists(final_, ec) && !overwrite)
    throw InputError(final_ + ": output folder exists (use --force to replace it)");
  const fs::path parent = fs::absolute(final_).parent_path();
  if (!fs::is_directory(parent, ec) && !fs::create_directories(parent, ec))
    throw InputError(final_ + ": cannot create parent folder " + parent.string() + ": " +
                     ec.message());
  staging_ = final_ + ".partial-" + std::to_string(getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec))
    throw InputError(final_ + ": cannot create output folder: " + ec.message());
}

StagingFolder::~StagingFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string StagingFolder::path(const std::string& relative) const {
  return (fs::path(staging_) / relative).string();
}

void StagingFolder::make_dir(const std::string& relative) const {
  fs::create_directories(fs::path(staging_) / relative);
}

void StagingFolder::commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!overwrite_) throw std::runtime_error(final_ + ": appeared while running; not replaced");
    const std::string old = final_ + ".old-" + std::to_string(getpid());
    fs::rename(final_, old);
    fs::rename(staging_, final_);
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, final_);
  }
  committed_ = true;
}

}  // namespace chopper
