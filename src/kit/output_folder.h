/// @file output_folder.h
/// @brief All output goes into a staging folder beside OUTDIR that is renamed into place only
/// when the run succeeds; a failed or killed run leaves no half-written OUTDIR.
#pragma once

#include <string>

namespace chopper {

class StagingFolder {
 public:
  /// @throws InputError when @p final_dir exists and !overwrite, or cannot be created.
  StagingFolder(const std::string& final_dir, bool overwrite);
  ~StagingFolder();  ///< removes the staging folder unless committed
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  /// Path of a file (or subfolder) inside the staging folder.
  std::string path(const std::string& relative) const;
  /// Create a subfolder of the staging folder.
  void make_dir(const std::string& relative) const;
  /// Rename the staging folder to OUTDIR (replacing an old one when overwriting).
  void commit();

 private:
  std::string final_;
  std::string staging_;
  bool overwrite_;
  bool committed_ = false;
};

}  // namespace chopper
