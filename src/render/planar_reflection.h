#pragma once
// Planar reflection (render.planar_reflection): the scene drawn a second time, through the camera
// mirrored in one plane (a floor, still water), which shows what a reflection in that plane holds
// wherever it is: the sides of objects the camera cannot see, what lies behind the camera or off
// screen. That is what screen-space reflections lack (the study's "screen-space bound"); the
// classic method of mirrors and water (Kilgard 1999, "Improving Shadows and Reflections via the
// Stencil Buffer"; Unreal's planar reflections). SSR takes its reflection from it on that plane
// (post::FrameInputs::planarReflection); nothing else reads it, so without SSR the graph culls it.
//
// The mirrored view is view·M (M the reflection in the plane) with the projection's y flipped, so
// that its triangles keep their winding (two reflections make none); its image is upside down,
// which the resolve reads back. Its G-buffer keeps only the plane's front side (a clip distance),
// and its lighting draws no sky and writes coverage as alpha: the resolve takes the sky from the
// prefiltered environment at the surface's roughness (shaders/render/planar_resolve.hlsl).
// Ground truth: the Embree reference of the study's reflection part, as for SSR.
#include <glm/glm.hpp>

#include "common/scene_data.hlsli"
#include "post/effect.h"
#include "render/scene_passes.h"

namespace afterglow::render {

// The reflection in the plane n·p = offset (n of unit length): p ↦ p − 2 (n·p − offset) n.
glm::mat4 planeReflection(glm::vec3 n, float offset);

// The mirrored view's frame constants from the camera's `f`, for an image of `size`.
shader::FrameConstants mirrorFrameConstants(const shader::FrameConstants& f, const RenderSettings& rs, glm::uvec2 size);

// The plane as (n, −offset) with n of unit length; throws naming render.planar_normal when it is zero.
glm::vec4 reflectionPlane(const RenderSettings& rs);

// The mirrored image's size: the scene's times render.planar_scale.
glm::uvec2 mirrorSize(glm::uvec2 scene, const RenderSettings& rs);

// The mirrored view's G-buffer (by `path`, render/visibility.h) and lighting (sp's view and prefix
// set to it, lit by `shadow`),
// its colour pyramid and the resolve onto the camera's lit frame `camera` (single-sample, `size`):
// RGBA16F "planar.reflection", rgb the reflected radiance, a its coverage, −1 off the plane.
// `planar` receives what the pyramid pass reads (it must outlive the frame's recording).
graph::ResourceId addPlanarReflection(ScenePassContext& sp, post::PostState& state, post::FrameInputs& planar, const LitFrame& camera,
                                      graph::ResourceId shadow, glm::uvec2 size, Geometry path);

}  // namespace afterglow::render
