#include "export/ecu_exports.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "export/csv.hpp"
#include "export/dcm_writer.hpp"
#include "export_sets.hpp"

namespace cf {
namespace {

// The asymmetric set marked as a calforge table file marks its tables: the
// map and the scalar for the ECU, the curve a diagnostic, plus a plant table.
TableSet marked_set() {
  TableSet s = test::asymmetric_set();
  s.tables[0].attributes["ecu"] = "yes";
  s.tables[2].attributes["ecu"] = "yes";
  Table plant{"plant_mass_kg", "kg", "vehicle mass", {}, {1400}, {{"plant", "yes"}}};
  s.tables.push_back(plant);
  return s;
}

std::vector<std::string> names_of(const TableSet& s) {
  std::vector<std::string> v;
  for (const Table& t : s.tables) v.push_back(t.name);
  return v;
}

using V = std::vector<std::string>;

TEST(ExportSelection, PicksByTheEcuAndPlantMarks) {
  const TableSet s = marked_set();
  EXPECT_EQ(names_of(export_selection(s, ExportTables::ecu)), (V{"torque_Nm", "max_power_kW"}));
  EXPECT_EQ(names_of(export_selection(s, ExportTables::computed)), (V{"torque_Nm", "derate_pct", "max_power_kW"}));
  EXPECT_EQ(names_of(export_selection(s, ExportTables::all)),
            (V{"torque_Nm", "derate_pct", "max_power_kW", "plant_mass_kg"}));
  EXPECT_EQ(export_selection(s, ExportTables::ecu).provenance.config_name, "demo.toml");
}

TEST(ExportSelection, DefaultIsWhatTheMainJobWrites) {
  for (const std::string& f : export_formats()) {
    EXPECT_EQ(default_export_tables(f), f == "csv" ? ExportTables::computed : ExportTables::ecu) << f;
  }
  EXPECT_EQ(parse_export_tables("ecu"), ExportTables::ecu);
  EXPECT_EQ(parse_export_tables("computed"), ExportTables::computed);
  EXPECT_EQ(parse_export_tables("all"), ExportTables::all);
  EXPECT_THROW(parse_export_tables("ECU"), UserError);
}

TEST(ExportSelection, NothingLeftIsAnErrorNamingTheSet) {
  TableSet s = test::asymmetric_set();
  try {
    export_selection(s, ExportTables::ecu);
    FAIL() << "no ECU table, no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("table set demo marks no table for the ECU"), std::string::npos) << e.what();
  }
  for (Table& t : s.tables) t.attributes["plant"] = "yes";
  EXPECT_THROW(export_selection(s, ExportTables::computed), UserError);
  EXPECT_EQ(export_selection(s, ExportTables::all).tables.size(), 3u);
}

TEST(EcuExports, EachFileHoldsItsFormatsDefaultSelection) {
  const TableSet s = marked_set();
  const EcuExports e = ecu_exports(s);
  V names;
  for (const auto& f : e.files) names.push_back(f.first);
  EXPECT_EQ(names, (V{"demo.dcm", "demo.a2l", "demo.cdfx", "demo_calib.h", "demo.csv", "cf_real.h", "cf_lut.h", "cf_lut.c"}));
  // The runtime files the headers include: exactly the tree's src/runtime copies.
  for (std::size_t k = 5; k < e.files.size(); ++k) {
    EXPECT_EQ(e.files[k].second, test::read_text(test::source_dir() / "src/runtime" / e.files[k].first)) << e.files[k].first;
  }
  EXPECT_EQ(e.files[0].second, dcm_text(export_selection(s, ExportTables::ecu)));
  EXPECT_EQ(e.files[4].second, csv_text(export_selection(s, ExportTables::computed)));
  EXPECT_EQ(e.files[3].second, export_text(export_selection(s, ExportTables::ecu), "c", CStorage::calib));
}

}  // namespace
}  // namespace cf
