#pragma once
// Internal to render/: shader compilation and mesh upload shared by the renderer and the HUD.
// Needs a current GLES 3 context.
#include <GLES3/gl3.h>

#include <array>
#include <string>
#include <vector>

#include "render/frame_profile.h"
#include "render/mesh.h"

namespace render::gl {

// Compiles and links a vertex + fragment program; throws RenderError with the info log.
GLuint program(const char* name, const char* vertex_src, const char* fragment_src);

// A mesh in GPU buffers: position (location 0), normal (1), colour (2, normalised bytes).
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;    // indices
  size_t capacity = 0;  // bytes allocated in vbo (dynamic meshes grow it)
  size_t index_capacity = 0;
  GLuint scratch_ibo = 0;       // drawVisible's gathered indices, made on first use
  size_t scratch_capacity = 0;  // bytes allocated in scratch_ibo
};

GpuMesh upload(const Mesh& mesh, GLenum usage = GL_STATIC_DRAW);
// Replaces the contents (growing the buffers if needed), for meshes that change per frame.
void update(GpuMesh& gpu, const Mesh& mesh);
void draw(const GpuMesh& gpu);
// Draws only the chunks of `mesh` (uploaded as `gpu`) whose boxes touch the view frustum of
// `viewproj` (column-major); returns the triangles drawn. Without chunks: the whole mesh.
// A chunk with coarser versions uses version k from 2^(k-1) * lod_distance_m from `eye` on, so a
// cell keeps about the same size on screen. The visible ranges go out in one draw call (gathered
// into a scratch index buffer when they are not contiguous): llvmpipe charges every call.
size_t drawVisible(GpuMesh& gpu, const Mesh& mesh, const std::array<float, 16>& viewproj,
                   const std::array<float, 3>& eye = {}, float lod_distance_m = 0);
void release(GpuMesh& gpu);

// Draw calls made through draw() and drawVisible() are counted into `profiler` (null: none), for
// the benchmarks' per-part breakdown.
void countInto(FrameProfiler* profiler);
FrameProfiler* counting();

// Throws RenderError naming `where` if GL has recorded an error.
void check(const char* where);

}  // namespace render::gl
