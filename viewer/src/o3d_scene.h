// The Filament scene of the viewer (internal): one function builds every layer of a ViewerScene into an
// Open3DScene, for the window and the screenshot alike.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "pgff/mapping/attributed_cloud.h"
#include "pgff/viewer/viewer.h"

namespace open3d::visualization::rendering {
class Open3DScene;
class Camera;
}  // namespace open3d::visualization::rendering

namespace pgff::viewer::detail {

/// Colours of the layers (sRGB): the figures' palette (render/src/figure_common.h).
inline constexpr render::Rgba8 kEstimatedColor{31, 119, 180, 255};
inline constexpr render::Rgba8 kOdometryColor{255, 127, 14, 255};
inline constexpr render::Rgba8 kGroundTruthColor{20, 20, 20, 255};
inline constexpr render::Rgba8 kLoopColor{214, 39, 40, 255};
inline constexpr render::Rgba8 kKeyframeColor{148, 103, 189, 255};
inline constexpr render::Rgba8 kFrameColor{255, 215, 0, 255};
inline constexpr render::Rgba8 kBackground{255, 255, 255, 255};
inline constexpr render::Rgba8 kMapGrey{200, 200, 200, 255};  ///< the map under a frame's scan
/// Above this many points a cloud also gets a random subsample that Open3D draws while the camera moves
/// (Open3DScene::LOD::FAST): what keeps orbiting interactive on llvmpipe, which shades vertices on one
/// thread (about 1 us a point on 2 shared cores), so the subsample's size sets the moving frame's cost:
/// 30 k instead of 100 k doubled the window's moving frame rate together with the render scale below
/// (viewer/README.md).
inline constexpr std::size_t kInteractivePoints = 30'000;
/// Point size of that subsample, px (the still view draws the map in 2 px points).
inline constexpr float kInteractivePointSize_px = 1.0f;
/// Render scale of the window's 3D view while its camera moves, in (0, 1]: the view renders into a texture
/// of this fraction of the widget's width and height, which the GUI stretches over the widget; full size
/// again when the camera stops (0.2 s after the last drag or wheel event). PGFF_VIEW_MOVING_SCALE
/// overrides the default (1 turns it off, for comparisons); a value outside (0, 1] is an InputError
/// naming the variable.
inline constexpr float kDefaultMovingRenderScale = 0.5f;
float MovingRenderScale();
/// Height of the staples that draw loop edges above the trajectory, m.
inline constexpr double kLoopLift_m = 3.0;

/// Replaces the scene's geometry by the layers of `state`; returns the colouring the colour bar shows
/// (the map's, or the scan's while the map is grey under it).
Coloring BuildScene(open3d::visualization::rendering::Open3DScene& o3d, const ViewerScene& scene,
                    const ViewState& state);

/// Rebuilds only the map (a new colouring, resolution or frame); returns the colour bar's colouring.
Coloring UpdateMapLayer(open3d::visualization::rendering::Open3DScene& o3d, const ViewerScene& scene,
                        const ViewState& state);
/// Rebuilds only the current frame's pose marker and scan (the scrubber).
void UpdateFrameLayers(open3d::visualization::rendering::Open3DScene& o3d, const ViewerScene& scene,
                       const ViewState& state);

/// White background, no post-processing (colours as given), the interaction LOD.
void PrepareView(open3d::visualization::rendering::Open3DScene& o3d);

/// Points the Open3D camera like `camera` (same look-at and projection as ViewCamera::Project).
void ApplyCamera(open3d::visualization::rendering::Camera& o3d_camera, const ViewCamera& camera);

/// The Open3D GUI resources (fonts, materials): PGFF_OPEN3D_RESOURCES, else the Debian package's folder.
std::string ResourcePath();

}  // namespace pgff::viewer::detail
