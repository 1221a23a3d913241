# The layers of src/ are enforced by the build (src/CMakeLists.txt: each
# module sees only its own headers and those of the modules it links). These
# tests prove it: each probe is a one-line source compiled with the include
# path of a lower module and including a header of a module above it (or a
# sibling it must not use); the build of the probe must fail because the
# header is not found. The probes are outside `all`; each test builds one.
#
#   lower module | header it must not reach
set(CF_LAYER_PROBES
  "formats|core/cycle.hpp"
  "core|components/motor_map.hpp"
  "components|models/battery.hpp"
  "models|regen/grid_sweep.hpp"
  "models|ev/ev_sim.hpp"
  "regen|ev/ev_config.hpp"
  "regen|export/c_header.hpp"
  "ev|ems/simulator.hpp"
  "ev|pipeline/regen_build.hpp"
  "ems|regen/grid_sweep.hpp"
  "ems|pipeline/table_outputs.hpp"
  "export|models/battery.hpp"
  "pipeline|study/study_spec.hpp"
  "formats|rt_load_set.h"
  "rt_model|rt_sim.h"
  "rt_model|core/cycle.hpp"
)
foreach(probe IN LISTS CF_LAYER_PROBES)
  string(REPLACE "|" ";" parts "${probe}")
  list(GET parts 0 module)
  list(GET parts 1 header)
  string(MAKE_C_IDENTIFIER "${header}" hid)
  set(id ${module}_${hid})
  set(src ${CMAKE_CURRENT_BINARY_DIR}/probe_${id}.cpp)
  file(WRITE ${src} "#include \"${header}\"\n")
  add_library(cf_layer_probe_${id} OBJECT EXCLUDE_FROM_ALL ${src})
  target_link_libraries(cf_layer_probe_${id} PRIVATE cf_${module})
  add_test(NAME Layers.${module}_cannot_include_${hid}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target cf_layer_probe_${id})
  # Passes only on "<header>: No such file", not on any other failure.
  string(REPLACE "." "\\." header_re "${header}")
  set_tests_properties(Layers.${module}_cannot_include_${hid} PROPERTIES
    PASS_REGULAR_EXPRESSION "${header_re}: No such file or directory"
    RESOURCE_LOCK cf_build_tree)  # one build of the tree at a time
endforeach()

# And the control: the same machinery builds a probe that includes a header
# its module may use (models -> core), so a failing probe above fails for the
# layer, not for the mechanism.
set(src ${CMAKE_CURRENT_BINARY_DIR}/probe_allowed.cpp)
file(WRITE ${src} "#include \"core/lut.hpp\"\n#include \"models/battery.hpp\"\n")
add_library(cf_layer_probe_allowed OBJECT EXCLUDE_FROM_ALL ${src})
target_link_libraries(cf_layer_probe_allowed PRIVATE cf_models)
add_test(NAME Layers.models_may_include_core
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target cf_layer_probe_allowed)
set_tests_properties(Layers.models_may_include_core PROPERTIES RESOURCE_LOCK cf_build_tree)
