#include "server/render/draw_list.hpp"

#include <cmath>

namespace hstsim::render {

void DrawList::clear() {
  vertices_.clear();
  batches_.clear();
  batches_.push_back({});
}

void DrawList::start_batch(Primitive primitive, bool clipped, const PixelRect& rect) {
  if (batches_.empty()) batches_.push_back({});
  DrawBatch& last = batches_.back();
  last.count = vertices_.size() - last.first;
  if (last.count == 0) {
    last.primitive = primitive;
    last.clipped = clipped;
    last.clip = rect;
    return;
  }
  batches_.push_back({vertices_.size(), 0, primitive, clipped, rect});
}

void DrawList::set_clip(const PixelRect& rect) { start_batch(batches_.empty() ? Primitive::fill : batches_.back().primitive, true, rect); }
void DrawList::clear_clip() { start_batch(batches_.empty() ? Primitive::fill : batches_.back().primitive, false, {}); }

void DrawList::use(Primitive primitive) {
  if (batches_.empty()) batches_.push_back({});
  const DrawBatch& last = batches_.back();
  if (last.primitive != primitive) start_batch(primitive, last.clipped, last.clip);
}

const std::vector<DrawBatch>& DrawList::batches() {
  if (batches_.empty()) batches_.push_back({});
  batches_.back().count = vertices_.size() - batches_.back().first;
  return batches_;
}

void DrawList::push(float x, float y, float u, float v, float len, float hw, float arc, float dash, float s, float t,
                    Rgba c) {
  vertices_.push_back({x, y, u, v, len, hw, arc, dash, s, t, {c.r, c.g, c.b, c.a}});
}

void DrawList::fill_rect(float x0, float y0, float x1, float y1, Rgba c) {
  if (!(x1 > x0) || !(y1 > y0)) return;
  use(Primitive::fill);
  const float n = -1.0f;
  push(x0, y0, 0, 0, 0, 0, 0, 0, n, n, c);
  push(x1, y0, 0, 0, 0, 0, 0, 0, n, n, c);
  push(x0, y1, 0, 0, 0, 0, 0, 0, n, n, c);
  push(x0, y1, 0, 0, 0, 0, 0, 0, n, n, c);
  push(x1, y0, 0, 0, 0, 0, 0, 0, n, n, c);
  push(x1, y1, 0, 0, 0, 0, 0, 0, n, n, c);
}

void DrawList::segment(PointF a, PointF b, float width, Rgba c, float dash, float arc) {
  use(Primitive::stroke);
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  // Direction and normal; a zero-length segment (a dot) gets any frame.
  const float ux = len > 1e-6f ? dx / len : 1.0f, uy = len > 1e-6f ? dy / len : 0.0f;
  const float nx = -uy, ny = ux;
  const float hw = 0.5f * width;
  const float e = hw + 1.0f;  // the quad reaches one pixel past the stroke for the soft edge
  const float n = -1.0f;
  auto corner = [&](float along, float across) {
    const float ox = a.x + ux * along + nx * across, oy = a.y + uy * along + ny * across;
    push(ox, oy, along, across, len, hw, arc, dash, n, n, c);
  };
  corner(-e, -e);
  corner(len + e, -e);
  corner(-e, e);
  corner(-e, e);
  corner(len + e, -e);
  corner(len + e, e);
}

void DrawList::polyline(std::span<const PointF> pts, float width, Rgba c, float dash) {
  float arc = 0.0f;
  std::size_t run = 0;  // points in the current unbroken run
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const PointF& p = pts[i];
    if (std::isnan(p.x) || std::isnan(p.y)) {
      if (run == 1) segment(pts[i - 1], pts[i - 1], width, c);
      run = 0;
      continue;
    }
    if (run > 0) {
      const PointF& q = pts[i - 1];
      segment(q, p, width, c, dash, arc);
      arc += std::hypot(p.x - q.x, p.y - q.y);
    }
    ++run;
  }
  if (run == 1) segment(pts.back(), pts.back(), width, c);
}

void DrawList::glyph_quad(const PointF (&p)[4], const PointF (&st)[4], Rgba c) {
  use(Primitive::glyph);
  auto v = [&](int k) { push(p[k].x, p[k].y, 0, 0, 0, 0, 0, 0, st[k].x, st[k].y, c); };
  v(0);
  v(1);
  v(2);
  v(2);
  v(1);
  v(3);
}

}  // namespace hstsim::render
