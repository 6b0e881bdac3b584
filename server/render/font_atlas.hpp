#pragma once
// Text for the figure: FreeType rasterises DejaVu Sans glyphs (grey-level, light hinting) into
// one single-channel atlas image on first use; the GL side uploads the rows that changed and
// draws each glyph as a textured quad on whole pixels, so text stays crisp. CPU only: the layout
// code measures text with it and tests can use it without a GL context.

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace hstsim::render {

enum class FontFace { regular, bold };

/// Where one glyph lies in the atlas and how it sits on the pen position (all in px).
struct Glyph {
  int x = 0, y = 0;       // top-left texel in the atlas
  int w = 0, h = 0;       // bitmap size
  int left = 0, top = 0;  // bitmap offset from the pen: right, and up from the baseline
  int advance = 0;        // pen advance
};

struct FontMetrics {
  int ascent = 0;       // px above the baseline
  int descent = 0;      // px below the baseline (positive)
  int line_height = 0;  // px, ascent + descent
};

/// The code points of UTF-8 text; an invalid byte becomes U+FFFD.
std::u32string decode_utf8(std::string_view text);

class FontAtlas {
 public:
  static constexpr int kSize = 2048;  // px, the atlas is kSize x kSize, one byte per texel

  /// Loads the faces; throws RenderError when the regular one cannot be read (the bold one
  /// falls back to regular).
  FontAtlas(const std::string& regular_path, const std::string& bold_path);
  /// The DejaVu faces of Debian's fonts-dejavu-core, or of $HSTSIM_FONT_DIR when set.
  static FontAtlas dejavu();
  ~FontAtlas();
  FontAtlas(FontAtlas&& other) noexcept;
  FontAtlas& operator=(FontAtlas&&) = delete;
  FontAtlas(const FontAtlas&) = delete;
  FontAtlas& operator=(const FontAtlas&) = delete;

  /// Rasterises on first use. Throws RenderError when the atlas is full.
  const Glyph& glyph(FontFace face, int px, char32_t code_point);
  FontMetrics metrics(FontFace face, int px);
  /// Pen advance of the whole text, px.
  int text_width(FontFace face, int px, std::string_view utf8);

  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  /// The atlas rows [first, second) written since the last call; first == second when none.
  std::pair<int, int> take_dirty_rows();
  /// Between frames: starts the atlas over once it is three quarters full, so that a long-lived
  /// renderer drawing at ever new sizes never runs out within a frame.
  void trim();

 private:
  struct Face;
  Face& face(FontFace f);
  void set_size(Face& f, int px);

  Face* regular_ = nullptr;
  Face* bold_ = nullptr;  // may be regular_
  void* library_ = nullptr;  // FT_Library, kept out of this header
  std::unordered_map<std::uint64_t, Glyph> glyphs_;
  std::vector<std::uint8_t> pixels_;
  int shelf_x_ = 0, shelf_y_ = 0, shelf_h_ = 0;  // the shelf being filled
  int dirty_lo_ = kSize, dirty_hi_ = 0;
};

}  // namespace hstsim::render
