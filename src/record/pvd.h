// ParaView data collections (.pvd): one file that lists a run's VTK snapshots
// in order, so ParaView plays them as a time series.
#pragma once

#include <string>
#include <vector>

namespace rc {

class PvdCollection {
public:
  /// One dataset: `file` relative to the .pvd's directory; datasets with the
  /// same step are shown together, told apart by `part` (fragments, bonds, ...).
  /// `label` (e.g. the snapshot name and creep time) goes in a comment.
  void add(double step, int part, const std::string &file, const std::string &label);
  bool empty() const { return datasets_.empty(); }
  /// Writes the collection (atomically).
  void write(const std::string &path) const;

  struct Dataset {
    double step = 0.0;
    int part = 0;
    std::string file, label;
  };
  /// The datasets so far, and back (a resumed run's collection).
  const std::vector<Dataset> &datasets() const { return datasets_; }
  void setDatasets(std::vector<Dataset> datasets) { datasets_ = std::move(datasets); }

private:
  std::vector<Dataset> datasets_;
};

} // namespace rc
