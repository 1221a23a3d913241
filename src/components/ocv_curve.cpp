#include "components/ocv_curve.hpp"

#include "components/component_file.hpp"
#include "core/format.hpp"
#include "core/lut.hpp"

namespace cf {

OcvCurveData load_ocv_curve(const std::filesystem::path& file) {
  ComponentFile f(file);
  Problems& pr = f.problems();
  OcvCurveData d;
  d.file = file;
  d.cell = f.text("meta.cell", false).value_or("");
  auto soc = f.reals("resampled.soc");
  auto ocv = f.reals("resampled.ocv_cell_V");
  if (soc) {
    try {
      Axis a(*soc, f.where("resampled.soc") + ": resampled.soc");
    } catch (const UserError& e) {
      for (const auto& p : e.problems()) pr.add(p);
    }
    if (!(soc->front() >= 0.0 && soc->back() <= 1.0))
      pr.add(f.where("resampled.soc"), "resampled.soc: must lie in [0, 1] (a fraction), has " + num(soc->front()) +
                                           " .. " + num(soc->back()));
  }
  if (ocv) {
    for (std::size_t i = 0; i < ocv->size(); ++i)
      if (!((*ocv)[i] > 0.0)) {
        pr.add(f.where("resampled.ocv_cell_V"),
               "resampled.ocv_cell_V[" + std::to_string(i) + "] = " + num((*ocv)[i]) + ": must be > 0");
        break;
      }
  }
  if (soc && ocv && soc->size() != ocv->size())
    pr.add(f.where("resampled.ocv_cell_V"), "resampled.ocv_cell_V: has " + std::to_string(ocv->size()) +
                                                " values, must have one per resampled.soc (" +
                                                std::to_string(soc->size()) + ")");
  pr.throw_if_any();
  d.soc = *soc;
  d.ocv_cell_V = *ocv;
  return d;
}

}  // namespace cf
