# `pgff view` (issue 23): the scene model (no GUI types; unit-tested without a display) and its Open3D
# GUI front end (Filament; needs an X display at run time, Xvfb in the tests).
find_package(X11 REQUIRED)  # the display check before Filament opens the display itself

pgff_add_module(NAME viewer
  SOURCES src/scene.cc src/display_cloud.cc src/coloring.cc src/view_camera.cc src/picking.cc
          src/frame_panel.cc src/timeline.cc src/bookmarks.cc src/screenshot_json.cc
          src/display.cc src/x11_display.cc src/o3d_scene.cc src/offscreen.cc src/window.cc src/window_panel.cc
          src/picking_widget.cc src/window_benchmark.cc src/run_view.cc
  DEPS pgff::render pgff::results pgff::eval pgff::common Eigen3::Eigen
  PRIVATE_DEPS Open3D::Open3D X11::X11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(pgff_viewer PRIVATE PGFF_OPEN3D_RESOURCES_DIR="${PGFF_OPEN3D_RESOURCES_DIR}")
