#include "record/pvd.h"

#include "record/files.h"

#include <fmt/format.h>

namespace rc {

void PvdCollection::add(double step, int part, const std::string &file, const std::string &label) {
  datasets_.push_back({step, part, file, label});
}

void PvdCollection::write(const std::string &path) const {
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "<Collection>\n";
  for (const Dataset &d : datasets_)
    xml += fmt::format("<!-- {} -->\n<DataSet timestep=\"{:.9g}\" part=\"{}\" file=\"{}\"/>\n",
                       d.label, d.step, d.part, d.file);
  xml += "</Collection>\n</VTKFile>\n";
  writeFileAtomic(path, xml);
}

} // namespace rc
