#include "render/gl_util.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "render/egl_context.h"

namespace render::gl {

namespace {
FrameProfiler* g_profiler = nullptr;

GLuint compile(const char* name, GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(size_t(std::max(len, 1)));
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw RenderError(std::string("render: shader ") + name +
                      (type == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") +
                      " does not compile: " + log.data());
  }
  return s;
}

void attributes() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, nx)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, r)));
}
}  // namespace

GLuint program(const char* name, const char* vertex_src, const char* fragment_src) {
  // Without a current context every GL call is a no-op; say so instead of an empty shader log.
  if (glGetString(GL_VERSION) == nullptr)
    throw RenderError(std::string("render: no current GL context for shader ") + name +
                      " (create a HeadlessContext or a window context first)");
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex_src);
  const GLuint fs = compile(name, GL_FRAGMENT_SHADER, fragment_src);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(size_t(std::max(len, 1)));
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw RenderError(std::string("render: shader ") + name + " does not link: " + log.data());
  }
  return p;
}

GpuMesh upload(const Mesh& mesh, GLenum usage) {
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glGenBuffers(1, &g.ibo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  g.capacity = std::max<size_t>(mesh.vertices.size() * sizeof(Vertex), sizeof(Vertex));
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(g.capacity),
               mesh.vertices.empty() ? nullptr : mesh.vertices.data(), usage);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  g.index_capacity = std::max<size_t>(mesh.indices.size() * sizeof(uint32_t), sizeof(uint32_t));
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(g.index_capacity),
               mesh.indices.empty() ? nullptr : mesh.indices.data(), usage);
  attributes();
  glBindVertexArray(0);
  g.count = GLsizei(mesh.indices.size());
  return g;
}

void update(GpuMesh& g, const Mesh& mesh) {
  glBindVertexArray(g.vao);
  const size_t vb = mesh.vertices.size() * sizeof(Vertex);
  const size_t ib = mesh.indices.size() * sizeof(uint32_t);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  if (vb > g.capacity) {
    g.capacity = vb * 2;
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(g.capacity), nullptr, GL_DYNAMIC_DRAW);
  }
  if (vb) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(vb), mesh.vertices.data());
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  if (ib > g.index_capacity) {
    g.index_capacity = ib * 2;
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(g.index_capacity), nullptr, GL_DYNAMIC_DRAW);
  }
  if (ib) glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, 0, GLsizeiptr(ib), mesh.indices.data());
  glBindVertexArray(0);
  g.count = GLsizei(mesh.indices.size());
}

void countInto(FrameProfiler* profiler) { g_profiler = profiler; }
FrameProfiler* counting() { return g_profiler; }

void draw(const GpuMesh& g) {
  if (g.count == 0) return;
  if (g_profiler) g_profiler->countDraw(g.count / 3);
  glBindVertexArray(g.vao);
  glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

size_t drawVisible(GpuMesh& g, const Mesh& mesh, const std::array<float, 16>& m,
                   const std::array<float, 3>& eye, float lod_distance_m) {
  const std::vector<MeshChunk>& chunks = mesh.chunks;
  if (chunks.empty()) {
    draw(g);
    return size_t(g.count) / 3;
  }
  // Frustum planes from the matrix rows (Gribb & Hartmann): w +- x, w +- y, w +- z >= 0.
  auto row = [&](int i) {
    return std::array<float, 4>{m[size_t(i)], m[size_t(4 + i)], m[size_t(8 + i)],
                                m[size_t(12 + i)]};
  };
  const auto r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  std::array<std::array<float, 4>, 6> planes{};
  for (int k = 0; k < 4; ++k) {
    const size_t i = size_t(k);
    planes[0][i] = r3[i] + r0[i];
    planes[1][i] = r3[i] - r0[i];
    planes[2][i] = r3[i] + r1[i];
    planes[3][i] = r3[i] - r1[i];
    planes[4][i] = r3[i] + r2[i];
    planes[5][i] = r3[i] - r2[i];
  }
  // Visible index ranges (first, count), adjacent ones merged.
  static thread_local std::vector<std::array<uint32_t, 2>> ranges;
  ranges.clear();
  size_t drawn = 0;
  for (const MeshChunk& c : chunks) {
    bool inside = true;
    for (const auto& p : planes) {
      // The box corner furthest along the plane normal.
      const float x = p[0] >= 0 ? c.max[0] : c.min[0];
      const float y = p[1] >= 0 ? c.max[1] : c.min[1];
      const float z = p[2] >= 0 ? c.max[2] : c.min[2];
      if (p[0] * x + p[1] * y + p[2] * z + p[3] < 0) {
        inside = false;
        break;
      }
    }
    if (!inside) continue;
    uint32_t first = c.first_index, count = c.index_count;
    if (lod_distance_m > 0 && !c.lods.empty()) {
      // Distance from the eye to the box.
      float d2 = 0;
      for (size_t k = 0; k < 3; ++k) {
        const float e = std::max({c.min[k] - eye[k], 0.0f, eye[k] - c.max[k]});
        d2 += e * e;
      }
      size_t level = 0;
      for (float reach = lod_distance_m; level < c.lods.size() && d2 >= reach * reach; reach *= 2)
        ++level;
      if (level > 0) {
        first = c.lods[level - 1][0];
        count = c.lods[level - 1][1];
      }
    }
    if (!ranges.empty() && ranges.back()[0] + ranges.back()[1] == first)
      ranges.back()[1] += count;
    else
      ranges.push_back({first, count});
    drawn += count / 3;
  }
  if (ranges.empty()) return 0;
  glBindVertexArray(g.vao);
  if (ranges.size() == 1) {
    glDrawElements(GL_TRIANGLES, GLsizei(ranges[0][1]), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(size_t(ranges[0][0]) * sizeof(uint32_t)));
  } else {
    static thread_local std::vector<uint32_t> gathered;
    gathered.clear();
    for (const auto& r : ranges)
      gathered.insert(gathered.end(), mesh.indices.begin() + r[0],
                      mesh.indices.begin() + r[0] + r[1]);
    if (g.scratch_ibo == 0) glGenBuffers(1, &g.scratch_ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.scratch_ibo);  // into the VAO, until restored below
    const size_t bytes = gathered.size() * sizeof(uint32_t);
    if (bytes > g.scratch_capacity) {
      g.scratch_capacity = bytes * 2;
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(g.scratch_capacity), nullptr,
                   GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, 0, GLsizeiptr(bytes), gathered.data());
    glDrawElements(GL_TRIANGLES, GLsizei(gathered.size()), GL_UNSIGNED_INT, nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  }
  if (g_profiler) g_profiler->countDraw(static_cast<long long>(drawn));
  glBindVertexArray(0);
  return drawn;
}

void release(GpuMesh& g) {
  if (g.scratch_ibo) glDeleteBuffers(1, &g.scratch_ibo);
  glDeleteVertexArrays(1, &g.vao);
  glDeleteBuffers(1, &g.vbo);
  glDeleteBuffers(1, &g.ibo);
  g = GpuMesh{};
}

void check(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR)
    throw RenderError(std::string("render: GL error ") + std::to_string(e) + " in " + where);
}

}  // namespace render::gl
