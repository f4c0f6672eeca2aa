# Headless figure rendering (issue 8): OSMesa offscreen GL, cairo composition, figure recipes, the report.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PGFF_OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PGFF_CAIRO REQUIRED IMPORTED_TARGET cairo)

pgff_add_module(NAME render
  SOURCES src/image.cc src/colormap.cc src/camera.cc src/gl_renderer.cc src/canvas.cc src/plot.cc
          src/figure_common.cc src/fig_weights.cc src/fig_trajectory.cc
          src/fig_failure.cc src/fig_neff.cc src/fig_hypotheses.cc src/fig_runtime.cc src/fig_map.cc
          src/figures.cc src/report.cc
  DEPS pgff::common pgff::eval pgff::results Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::PGFF_OSMESA PkgConfig::PGFF_CAIRO fmt::fmt)
