#pragma once
// The frame as triangles, built on the CPU and drawn by one shader in one pass per clip
// rectangle. Every vertex carries what the fragment shader needs to shade its own primitive:
//  - a fill: full coverage (rectangles on whole pixels stay crisp);
//  - a stroke segment: its position in the segment's frame, so coverage = the distance to the
//    segment's centre line (a capsule: round caps and joins), box-filtered over one pixel; this is
//    the anti-aliasing, no multisampling needed; optional dashes by arc length;
//  - a glyph: atlas coordinates, coverage = the glyph's grey level.

#include <cstdint>
#include <span>
#include <vector>

#include "server/render/figure_layout.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::render {

struct PointF {
  float x = 0.0f, y = 0.0f;  // px, image coordinates
};

/// The vertex format of the shader (44 bytes).
struct Vertex {
  float x, y;           // px, image coordinates
  float u, v;           // px, along and across the stroke segment from its start
  float len, half_w;    // px, segment length and half width; half_w == 0 marks a fill
  float arc, dash;      // px, arc length at the segment's start, dash length (0 = solid)
  float s, t;           // atlas texture coordinates, s < 0 for anything but a glyph
  std::uint8_t rgba[4];
};
static_assert(sizeof(Vertex) == 44);

/// Which fragment shader a vertex needs. Separate programs rather than one with branches:
/// llvmpipe evaluates both sides of a branch on varyings, so every background pixel would pay for
/// a texture fetch and a distance.
enum class Primitive { fill, stroke, glyph };

/// A run of vertices of one primitive kind drawn with one scissor rectangle (or none), in order.
struct DrawBatch {
  std::size_t first = 0, count = 0;  // vertices
  Primitive primitive = Primitive::fill;
  bool clipped = false;
  PixelRect clip;
};

class DrawList {
 public:
  void clear();
  /// Vertices added from now on are clipped to `rect` (or not at all).
  void set_clip(const PixelRect& rect);
  void clear_clip();

  /// An axis-aligned rectangle, no anti-aliasing: give whole pixels for crisp edges.
  void fill_rect(float x0, float y0, float x1, float y1, Rgba c);
  /// An anti-aliased stroke from a to b of `width` px; dashed from arc length `arc` when dash > 0.
  void segment(PointF a, PointF b, float width, Rgba c, float dash = 0.0f, float arc = 0.0f);
  /// Consecutive segments; a point with a NaN coordinate breaks the line. Dashes run on across
  /// joints. A lone point becomes a dot.
  void polyline(std::span<const PointF> points, float width, Rgba c, float dash = 0.0f);
  /// A textured quad: corners top-left, top-right, bottom-left, bottom-right on screen, each with
  /// its atlas coordinates.
  void glyph_quad(const PointF (&p)[4], const PointF (&st)[4], Rgba c);

  const std::vector<Vertex>& vertices() const { return vertices_; }
  /// The batches, the last one closed.
  const std::vector<DrawBatch>& batches();

 private:
  void push(float x, float y, float u, float v, float len, float hw, float arc, float dash, float s, float t, Rgba c);
  void start_batch(Primitive primitive, bool clipped, const PixelRect& rect);
  void use(Primitive primitive);

  std::vector<Vertex> vertices_;
  std::vector<DrawBatch> batches_;
};

}  // namespace hstsim::render
