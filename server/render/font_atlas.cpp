#include "server/render/font_atlas.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>

#include "server/render/renderer.hpp"

#ifndef HSTSIM_FONT_DIR
#define HSTSIM_FONT_DIR "/usr/share/fonts/truetype/dejavu"
#endif

namespace hstsim::render {

struct FontAtlas::Face {
  FT_Face ft = nullptr;
  int px = 0;  // the size FT_Set_Pixel_Sizes was last called with
  int index = 0;
};

std::u32string decode_utf8(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      out.push_back(c);
      ++i;
      continue;
    } else if ((c >> 5) == 0x6) {
      n = 1, cp = c & 0x1F;
    } else if ((c >> 4) == 0xE) {
      n = 2, cp = c & 0x0F;
    } else if ((c >> 3) == 0x1E) {
      n = 3, cp = c & 0x07;
    }
    bool ok = n > 0 && i + n < s.size();
    for (int k = 1; ok && k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      ok = (cc >> 6) == 0x2;
      cp = (cp << 6) | (cc & 0x3F);
    }
    out.push_back(ok ? cp : U'\uFFFD');
    i += ok ? n + 1 : 1;
  }
  return out;
}

FontAtlas::FontAtlas(const std::string& regular_path, const std::string& bold_path) {
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib) != 0) throw RenderError("FreeType: cannot initialise");
  library_ = lib;
  auto open = [&](const std::string& path, int index) -> Face* {
    FT_Face ft = nullptr;
    if (FT_New_Face(lib, path.c_str(), 0, &ft) != 0) return nullptr;
    return new Face{ft, 0, index};
  };
  regular_ = open(regular_path, 0);
  if (!regular_) {
    FT_Done_FreeType(lib);
    library_ = nullptr;
    throw RenderError("FreeType: cannot read the font " + regular_path + " (Debian package fonts-dejavu-core)");
  }
  bold_ = open(bold_path, 1);
  if (!bold_) bold_ = regular_;
  pixels_.assign(static_cast<std::size_t>(kSize) * kSize, 0);
  dirty_lo_ = 0;
  dirty_hi_ = kSize;
}

FontAtlas FontAtlas::dejavu() {
  const char* env = std::getenv("HSTSIM_FONT_DIR");
  const std::string dir = env && *env ? env : HSTSIM_FONT_DIR;
  return FontAtlas(dir + "/DejaVuSans.ttf", dir + "/DejaVuSans-Bold.ttf");
}

FontAtlas::FontAtlas(FontAtlas&& o) noexcept
    : regular_(std::exchange(o.regular_, nullptr)),
      bold_(std::exchange(o.bold_, nullptr)),
      library_(std::exchange(o.library_, nullptr)),
      glyphs_(std::move(o.glyphs_)),
      pixels_(std::move(o.pixels_)),
      shelf_x_(o.shelf_x_),
      shelf_y_(o.shelf_y_),
      shelf_h_(o.shelf_h_),
      dirty_lo_(o.dirty_lo_),
      dirty_hi_(o.dirty_hi_) {}

FontAtlas::~FontAtlas() {
  if (bold_ && bold_ != regular_) {
    FT_Done_Face(bold_->ft);
    delete bold_;
  }
  if (regular_) {
    FT_Done_Face(regular_->ft);
    delete regular_;
  }
  if (library_) FT_Done_FreeType(static_cast<FT_Library>(library_));
}

FontAtlas::Face& FontAtlas::face(FontFace f) { return f == FontFace::bold ? *bold_ : *regular_; }

void FontAtlas::set_size(Face& f, int px) {
  if (f.px == px) return;
  if (FT_Set_Pixel_Sizes(f.ft, 0, static_cast<FT_UInt>(px)) != 0)
    throw RenderError("FreeType: cannot set the size " + std::to_string(px) + " px");
  f.px = px;
}

FontMetrics FontAtlas::metrics(FontFace which, int px) {
  Face& f = face(which);
  set_size(f, px);
  FontMetrics m;
  m.ascent = static_cast<int>((f.ft->size->metrics.ascender + 63) >> 6);
  m.descent = static_cast<int>((-f.ft->size->metrics.descender + 63) >> 6);
  m.line_height = m.ascent + m.descent;
  return m;
}

const Glyph& FontAtlas::glyph(FontFace which, int px, char32_t cp) {
  Face& f = face(which);
  const std::uint64_t key = (static_cast<std::uint64_t>(f.index) << 56) | (static_cast<std::uint64_t>(px) << 32) | cp;
  if (auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;

  set_size(f, px);
  if (FT_Load_Char(f.ft, cp, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0)
    throw RenderError("FreeType: cannot render U+" + std::to_string(static_cast<unsigned>(cp)));
  const FT_GlyphSlot slot = f.ft->glyph;
  const FT_Bitmap& bm = slot->bitmap;
  Glyph g;
  g.w = static_cast<int>(bm.width);
  g.h = static_cast<int>(bm.rows);
  g.left = slot->bitmap_left;
  g.top = slot->bitmap_top;
  g.advance = static_cast<int>((slot->advance.x + 32) >> 6);

  // Shelf packing with a one-texel gutter so that neighbours never bleed into each other.
  if (g.w > 0 && g.h > 0) {
    if (shelf_x_ + g.w + 1 > kSize) {
      shelf_y_ += shelf_h_ + 1;
      shelf_x_ = 0;
      shelf_h_ = 0;
    }
    if (shelf_y_ + g.h + 1 > kSize || g.w + 1 > kSize) throw RenderError("the glyph atlas is full");
    g.x = shelf_x_;
    g.y = shelf_y_;
    for (int r = 0; r < g.h; ++r) {
      const unsigned char* src = bm.buffer + static_cast<std::ptrdiff_t>(r) * bm.pitch;
      std::copy(src, src + g.w, pixels_.begin() + static_cast<std::ptrdiff_t>(g.y + r) * kSize + g.x);
    }
    shelf_x_ += g.w + 1;
    shelf_h_ = std::max(shelf_h_, g.h);
    dirty_lo_ = std::min(dirty_lo_, g.y);
    dirty_hi_ = std::max(dirty_hi_, g.y + g.h);
  }
  return glyphs_.emplace(key, g).first->second;
}

int FontAtlas::text_width(FontFace face_id, int px, std::string_view utf8) {
  int w = 0;
  for (char32_t cp : decode_utf8(utf8)) w += glyph(face_id, px, cp).advance;
  return w;
}

std::pair<int, int> FontAtlas::take_dirty_rows() {
  if (dirty_lo_ >= dirty_hi_) return {0, 0};
  const std::pair<int, int> r{dirty_lo_, dirty_hi_};
  dirty_lo_ = kSize;
  dirty_hi_ = 0;
  return r;
}

void FontAtlas::trim() {
  if (shelf_y_ < kSize * 3 / 4) return;
  glyphs_.clear();
  std::fill(pixels_.begin(), pixels_.end(), 0);
  shelf_x_ = shelf_y_ = shelf_h_ = 0;
  dirty_lo_ = 0;
  dirty_hi_ = kSize;
}

}  // namespace hstsim::render
