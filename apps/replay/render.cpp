// apps/replay/render.cpp: a trial drawn with Cairo; GIF frames quantised to a fixed palette and encoded by giflib.
#include "render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include <cairo-svg.h>
#include <cairo.h>
#include <gif_lib.h>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace replay {

namespace {

struct Colour {
    double r = 0.0;
    double g = 0.0;
    double b = 0.0;
};

constexpr Colour kLightColours[2]{{0.85, 0.10, 0.10}, {0.10, 0.62, 0.15}};  // A red, B green (the paper's)
/// Trajectory colour of each driving layer (index; more layers cycle).
constexpr std::array<Colour, 4> kLayerColours{
    {{0.15, 0.35, 0.85}, {0.95, 0.55, 0.05}, {0.55, 0.20, 0.70}, {0.2, 0.2, 0.2}}};

Colour layerColour(int layer) { return kLayerColours[static_cast<std::size_t>(layer) % kLayerColours.size()]; }

void setColour(cairo_t* cr, Colour c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

/// The mapping from arena centimetres (y up) to image pixels (y down), with the bands for title and legend.
struct Frame {
    double scale = 1.0;   ///< px per cm
    double left = 0.0;    ///< px of x = 0
    double bottom = 0.0;  ///< px of y = 0
    double size = 0.0;    ///< image size, px

    Frame(const sim::WorldConfig& world, int imageSize) : size(imageSize)
    {
        const double band = 0.075 * size;  // title on top, legend at the bottom
        const double margin = 0.03 * size;
        const double width = size - 2.0 * margin;
        const double height = size - 2.0 * band;
        scale = std::min(width / world.arenaWidth, height / world.arenaHeight);
        left = (size - scale * world.arenaWidth) / 2.0;
        bottom = band + (height + scale * world.arenaHeight) / 2.0;
    }
    double x(double cm) const { return left + scale * cm; }
    double y(double cm) const { return bottom - scale * cm; }
    double len(double cm) const { return scale * cm; }
};

void circle(cairo_t* cr, const Frame& f, sim::Vec2 c, double radiusPx)
{
    cairo_new_sub_path(cr);
    cairo_arc(cr, f.x(c.x), f.y(c.y), radiusPx, 0.0, 2.0 * M_PI);
}

void drawText(cairo_t* cr, double x, double y, double fontPx, const std::string& text, Colour c = {})
{
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, fontPx);
    setColour(cr, c);
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, text.c_str());
}

/// Background, arena, obstacles, title and legend: everything that does not move.
void drawScene(cairo_t* cr, const Frame& f, const TraceRecording& rec, const RenderSettings& settings)
{
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    cairo_rectangle(cr, f.x(0.0), f.y(rec.world.arenaHeight), f.len(rec.world.arenaWidth),
                    f.len(rec.world.arenaHeight));
    cairo_set_source_rgb(cr, 0.96, 0.96, 0.94);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, std::max(1.0, f.size / 300.0));
    cairo_stroke(cr);

    for (const sim::Obstacle& o : rec.obstacles) {
        cairo_save(cr);
        cairo_translate(cr, f.x(o.centre.x), f.y(o.centre.y));
        cairo_rotate(cr, -o.angle);  // y points down in the image, so angles turn the other way
        cairo_rectangle(cr, -f.len(o.halfWidth), -f.len(o.halfHeight), f.len(2.0 * o.halfWidth),
                        f.len(2.0 * o.halfHeight));
        cairo_restore(cr);
        cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
        cairo_fill(cr);
    }

    // The title shrinks to fit the width (a long file path would run off the image).
    double font = 0.032 * f.size;
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, font);
    cairo_text_extents_t title;
    cairo_text_extents(cr, settings.title.c_str(), &title);
    if (title.x_advance > 0.94 * f.size) font *= 0.94 * f.size / title.x_advance;
    drawText(cr, 0.03 * f.size, 0.045 * f.size, font, settings.title);

    // Legend: one swatch per layer that can drive, then the lights and the markers; wraps onto a second row.
    const double small = 0.022 * f.size;
    const double margin = 0.03 * f.size;
    double x = margin;
    double y = f.size - 0.045 * f.size;
    auto entry = [&](const Colour* c, const std::string& label) {
        cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, small);
        cairo_text_extents_t extents;
        cairo_text_extents(cr, label.c_str(), &extents);
        const double width = (c ? small * 1.5 : 0.0) + extents.x_advance;
        if (x + width > f.size - margin) {
            x = margin;
            y += small * 1.4;
        }
        if (c) {
            cairo_rectangle(cr, x, y - small * 0.7, small * 1.1, small * 0.7);
            setColour(cr, *c);
            cairo_fill(cr);
            x += small * 1.5;
        }
        drawText(cr, x, y, small, label);
        x += extents.x_advance + small;
    };
    for (std::size_t k = 0; k < rec.layerNames.size(); ++k) {
        const Colour c = layerColour(static_cast<int>(k));
        entry(&c, "driven by " + rec.layerNames[k]);
    }
    entry(&kLightColours[0], "light A");
    entry(&kLightColours[1], "light B");
    entry(nullptr, "ring: target");
    entry(nullptr, "*: right touch");
    entry(nullptr, "x: wrong touch");
    entry(nullptr, "small ring: collision");
}

/// The lights where they are after `stepCount` steps, the places they left (faded, with a dashed move line)
/// and a ring around the target.
void drawLights(cairo_t* cr, const Frame& f, const TraceRecording& rec, std::size_t stepCount)
{
    const double r = std::max(3.0, f.len(1.5));
    std::array<sim::Vec2, 2> current = rec.startLights;
    for (std::size_t s = 0; s < stepCount; ++s) {
        const std::array<sim::Vec2, 2>& next = rec.steps[s].lights;
        for (int i = 0; i < 2; ++i) {
            const std::size_t li = static_cast<std::size_t>(i);
            if (next[li].x == current[li].x && next[li].y == current[li].y) continue;
            circle(cr, f, current[li], r);
            setColour(cr, kLightColours[li], 0.35);
            cairo_set_line_width(cr, std::max(1.0, f.size / 400.0));
            cairo_stroke(cr);
            const double dashes[] = {f.size / 150.0, f.size / 150.0};
            cairo_set_dash(cr, dashes, 2, 0.0);
            cairo_move_to(cr, f.x(current[li].x), f.y(current[li].y));
            cairo_line_to(cr, f.x(next[li].x), f.y(next[li].y));
            cairo_stroke(cr);
            cairo_set_dash(cr, nullptr, 0, 0.0);
            current[li] = next[li];
        }
    }
    for (int i = 0; i < 2; ++i) {
        const std::size_t li = static_cast<std::size_t>(i);
        circle(cr, f, current[li], f.len(rec.world.robotRadius + rec.world.touchMargin));
        setColour(cr, kLightColours[li], 0.15);
        cairo_fill(cr);
        circle(cr, f, current[li], r);
        setColour(cr, kLightColours[li]);
        cairo_fill(cr);
        if (i == static_cast<int>(rec.target)) {
            circle(cr, f, current[li], r * 2.2);
            cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
            cairo_set_line_width(cr, std::max(1.0, f.size / 300.0));
            cairo_stroke(cr);
        }
        drawText(cr, f.x(current[li].x) + r * 2.4, f.y(current[li].y) - r, 0.03 * f.size, i == 0 ? "A" : "B",
                 kLightColours[li]);
    }
}

/// The trajectory of the first `stepCount` steps, each segment in its driving layer's colour, with a tick and
/// the step number every `kTickSteps` steps (time along the path).
constexpr std::size_t kTickSteps = 50;

void drawPath(cairo_t* cr, const Frame& f, const TraceRecording& rec, std::size_t stepCount)
{
    cairo_set_line_width(cr, std::max(1.0, f.size / 250.0));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    sim::Pose previous = rec.start;
    for (std::size_t s = 0; s < stepCount; ++s) {
        const TraceStep& step = rec.steps[s];
        cairo_move_to(cr, f.x(previous.x), f.y(previous.y));
        cairo_line_to(cr, f.x(step.pose.x), f.y(step.pose.y));
        setColour(cr, layerColour(step.drivingLayer));
        cairo_stroke(cr);
        previous = step.pose;
    }
    const double tick = std::max(1.5, f.size / 300.0);
    for (std::size_t s = kTickSteps; s <= stepCount; s += kTickSteps) {
        const sim::Pose& pose = rec.steps[s - 1].pose;
        cairo_new_sub_path(cr);
        cairo_arc(cr, f.x(pose.x), f.y(pose.y), tick, 0.0, 2.0 * M_PI);
        cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
        cairo_fill(cr);
        drawText(cr, f.x(pose.x) + 1.5 * tick, f.y(pose.y) - 1.5 * tick, 0.018 * f.size, std::to_string(s),
                 {0.25, 0.25, 0.25});
    }
}

/// Touches and collisions of the first `stepCount` steps where they happened, drawn last so that the robot
/// disc never hides them (a robot stuck against an obstacle sits on its collision mark).
void drawMarkers(cairo_t* cr, const Frame& f, const TraceRecording& rec, std::size_t stepCount)
{
    const double mark = std::max(3.0, f.size / 120.0);
    for (std::size_t s = 0; s < stepCount; ++s) {
        const TraceStep& step = rec.steps[s];
        const double x = f.x(step.pose.x);
        const double y = f.y(step.pose.y);
        if (step.events.newCollision) {  // a black ring with a white halo: visible on the yellow disc too
            cairo_new_sub_path(cr);
            cairo_arc(cr, x, y, mark * 0.55, 0.0, 2.0 * M_PI);
            cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
            cairo_set_line_width(cr, std::max(2.5, f.size / 160.0));
            cairo_stroke_preserve(cr);
            cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
            cairo_set_line_width(cr, std::max(1.2, f.size / 400.0));
            cairo_stroke(cr);
        }
        if (!step.events.touched) continue;
        const Colour c = kLightColours[static_cast<int>(step.events.touchedLight)];
        cairo_set_line_width(cr, std::max(1.5, f.size / 200.0));
        if (step.events.correct) {  // a star: three crossing strokes
            for (int k = 0; k < 3; ++k) {
                const double a = k * M_PI / 3.0;
                cairo_move_to(cr, x - mark * std::cos(a), y - mark * std::sin(a));
                cairo_line_to(cr, x + mark * std::cos(a), y + mark * std::sin(a));
            }
        } else {
            cairo_move_to(cr, x - mark, y - mark);
            cairo_line_to(cr, x + mark, y + mark);
            cairo_move_to(cr, x - mark, y + mark);
            cairo_line_to(cr, x + mark, y - mark);
        }
        setColour(cr, c);
        cairo_stroke(cr);
    }
}

/// The robot: a disc of its radius with a heading line (start drawn hollow, current pose filled).
void drawRobot(cairo_t* cr, const Frame& f, const sim::Pose& pose, double radiusCm, bool filled)
{
    const double r = std::max(3.0, f.len(radiusCm));
    circle(cr, f, {pose.x, pose.y}, r);
    cairo_set_line_width(cr, std::max(1.0, f.size / 300.0));
    if (filled) {
        cairo_set_source_rgb(cr, 0.95, 0.85, 0.20);
        cairo_fill_preserve(cr);
    }
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_stroke(cr);
    cairo_move_to(cr, f.x(pose.x), f.y(pose.y));
    cairo_line_to(cr, f.x(pose.x) + 1.6 * r * std::cos(pose.heading), f.y(pose.y) - 1.6 * r * std::sin(pose.heading));
    cairo_stroke(cr);
}

/// The step counter and the driving layer of an animation frame, on the right of the title band.
void drawCounter(cairo_t* cr, const Frame& f, const TraceRecording& rec, std::size_t stepCount)
{
    const int layer =
        stepCount == 0 ? (rec.steps.empty() ? 0 : rec.steps[0].drivingLayer) : rec.steps[stepCount - 1].drivingLayer;
    char text[160];
    std::snprintf(text, sizeof text, "step %zu/%zu  driving: %s", stepCount, rec.steps.size(),
                  rec.layerNames.empty() ? "-" : rec.layerNames[static_cast<std::size_t>(layer)].c_str());
    drawText(cr, 0.03 * f.size, 0.068 * f.size, 0.024 * f.size, text, layerColour(layer));
}

void drawPicture(cairo_t* cr, const TraceRecording& rec, const RenderSettings& settings, std::size_t stepCount,
                 bool animated)
{
    const Frame f(rec.world, settings.size);
    drawScene(cr, f, rec, settings);
    drawLights(cr, f, rec, stepCount);
    drawPath(cr, f, rec, stepCount);
    if (!animated) drawRobot(cr, f, rec.start, rec.world.robotRadius, false);
    const sim::Pose& now = stepCount == 0 ? rec.start : rec.steps[stepCount - 1].pose;
    drawRobot(cr, f, now, rec.world.robotRadius, true);
    drawMarkers(cr, f, rec, stepCount);
    if (animated) drawCounter(cr, f, rec, stepCount);
}

cairo_status_t appendBytes(void* closure, const unsigned char* data, unsigned int length)
{
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const std::string& path)
{
    if (status != CAIRO_STATUS_SUCCESS)
        throw common::Error("cannot render " + path + ": " + cairo_status_to_string(status));
}

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

std::string renderPng(const TraceRecording& rec, const RenderSettings& settings, const std::string& path)
{
    Surface surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, settings.size, settings.size),
                    cairo_surface_destroy);
    {
        Context cr(cairo_create(surface.get()), cairo_destroy);
        drawPicture(cr.get(), rec, settings, rec.steps.size(), false);
        check(cairo_status(cr.get()), path);
    }
    std::string bytes;
    check(cairo_surface_write_to_png_stream(surface.get(), appendBytes, &bytes), path);
    return bytes;
}

std::string renderSvg(const TraceRecording& rec, const RenderSettings& settings, const std::string& path)
{
    std::string bytes;
    Surface surface(cairo_svg_surface_create_for_stream(appendBytes, &bytes, settings.size, settings.size),
                    cairo_surface_destroy);
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);  // width="600px", not points
    {
        Context cr(cairo_create(surface.get()), cairo_destroy);
        drawPicture(cr.get(), rec, settings, rec.steps.size(), false);
        check(cairo_status(cr.get()), path);
    }
    cairo_surface_finish(surface.get());
    check(cairo_surface_status(surface.get()), path);
    return bytes;
}

// ---- GIF ---------------------------------------------------------------------------------------

/// The fixed palette: a 6 x 6 x 6 colour cube (216 entries; the drawing uses few colours, and anti-aliased
/// edges land on neighbouring cube entries), padded with greys to 256.
ColorMapObject* makePalette()
{
    std::array<GifColorType, 256> colours{};
    for (int i = 0; i < 216; ++i) {
        colours[static_cast<std::size_t>(i)] = {static_cast<GifByteType>((i / 36) * 51),
                                                static_cast<GifByteType>(((i / 6) % 6) * 51),
                                                static_cast<GifByteType>((i % 6) * 51)};
    }
    for (int i = 216; i < 256; ++i) {
        const auto grey = static_cast<GifByteType>((i - 216) * 255 / 39);
        colours[static_cast<std::size_t>(i)] = {grey, grey, grey};
    }
    return GifMakeMapObject(256, colours.data());
}

/// Nearest cube entry of one premultiplied ARGB32 pixel (the picture is opaque, so premultiplying is a no-op).
GifByteType paletteIndex(std::uint32_t pixel)
{
    const auto level = [](std::uint32_t channel) { return (channel * 5 + 127) / 255; };
    return static_cast<GifByteType>(level((pixel >> 16) & 0xff) * 36 + level((pixel >> 8) & 0xff) * 6 +
                                    level(pixel & 0xff));
}

/// The palette entry used as "unchanged" in sub-rectangle frames: a padding grey that paletteIndex never returns.
constexpr GifByteType kTransparent = 255;

int appendGifBytes(GifFileType* gif, const GifByteType* data, int length)
{
    static_cast<std::string*>(gif->UserData)
        ->append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(length));
    return length;
}

class GifWriter {
public:
    GifWriter(std::string& bytes, int size, const std::string& path) : m_size(size), m_path(path)
    {
        int error = 0;
        m_gif = EGifOpen(&bytes, appendGifBytes, &error);
        if (!m_gif) fail(error);
        EGifSetGifVersion(m_gif, true);  // GIF89a: frame delays and the loop extension
        ColorMapObject* palette = makePalette();
        const int status = EGifPutScreenDesc(m_gif, size, size, 8, 0, palette);
        GifFreeMapObject(palette);
        if (status == GIF_ERROR) fail(m_gif->Error);
        // NETSCAPE2.0 application extension: loop forever.
        const GifByteType loop[3] = {1, 0, 0};
        if (EGifPutExtensionLeader(m_gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
            EGifPutExtensionBlock(m_gif, 11, "NETSCAPE2.0") == GIF_ERROR ||
            EGifPutExtensionBlock(m_gif, 3, loop) == GIF_ERROR || EGifPutExtensionTrailer(m_gif) == GIF_ERROR)
            fail(m_gif->Error);
        m_line.resize(static_cast<std::size_t>(size));
    }
    ~GifWriter()
    {
        if (m_gif) {
            int error = 0;
            EGifCloseFile(m_gif, &error);
        }
    }
    GifWriter(const GifWriter&) = delete;
    GifWriter& operator=(const GifWriter&) = delete;

    /// Adds a frame. Only the rectangle of pixels that differ from the previous frame is written, and inside it
    /// the unchanged pixels are transparent (kTransparent, an entry paletteIndex never produces), so a frame in
    /// which only the robot moved costs a few hundred bytes instead of the whole picture.
    void addFrame(cairo_surface_t* surface, int delayCentiseconds)
    {
        cairo_surface_flush(surface);
        const unsigned char* data = cairo_image_surface_get_data(surface);
        const int stride = cairo_image_surface_get_stride(surface);
        const std::size_t n = static_cast<std::size_t>(m_size);
        m_current.resize(n * n);
        for (int y = 0; y < m_size; ++y) {
            const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
            for (int x = 0; x < m_size; ++x)
                m_current[static_cast<std::size_t>(y) * n + static_cast<std::size_t>(x)] = paletteIndex(row[x]);
        }
        // The changed rectangle [x0, x1) x [y0, y1); the whole picture for the first frame.
        int x0 = 0, y0 = 0, x1 = m_size, y1 = m_size;
        const bool first = m_previous.empty();
        if (!first) {
            x0 = m_size, y0 = m_size, x1 = 0, y1 = 0;
            for (int y = 0; y < m_size; ++y)
                for (int x = 0; x < m_size; ++x) {
                    const std::size_t i = static_cast<std::size_t>(y) * n + static_cast<std::size_t>(x);
                    if (m_current[i] == m_previous[i]) continue;
                    x0 = std::min(x0, x);
                    x1 = std::max(x1, x + 1);
                    y0 = std::min(y0, y);
                    y1 = std::max(y1, y + 1);
                }
            if (x1 <= x0) x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // nothing changed: one transparent pixel holds the delay
        }
        GraphicsControlBlock control{};
        control.DisposalMode = DISPOSE_DO_NOT;
        control.DelayTime = delayCentiseconds;
        control.TransparentColor = first ? NO_TRANSPARENT_COLOR : kTransparent;
        GifByteType extension[4];
        EGifGCBToExtension(&control, extension);
        if (EGifPutExtension(m_gif, GRAPHICS_EXT_FUNC_CODE, 4, extension) == GIF_ERROR ||
            EGifPutImageDesc(m_gif, x0, y0, x1 - x0, y1 - y0, false, nullptr) == GIF_ERROR)
            fail(m_gif->Error);
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * n + static_cast<std::size_t>(x);
                m_line[static_cast<std::size_t>(x - x0)] =
                    !first && m_current[i] == m_previous[i] ? kTransparent : m_current[i];
            }
            if (EGifPutLine(m_gif, m_line.data(), x1 - x0) == GIF_ERROR) fail(m_gif->Error);
        }
        m_previous.swap(m_current);
    }

    void close()
    {
        int error = 0;
        GifFileType* gif = m_gif;
        m_gif = nullptr;
        if (EGifCloseFile(gif, &error) == GIF_ERROR) fail(error);
    }

private:
    [[noreturn]] void fail(int error) const
    {
        throw common::Error("cannot encode " + m_path + ": " + GifErrorString(error));
    }

    GifFileType* m_gif = nullptr;
    int m_size;
    std::string m_path;
    std::vector<GifByteType> m_line;
    std::vector<GifByteType> m_previous;  ///< palette indices of the picture shown so far (empty: no frame yet)
    std::vector<GifByteType> m_current;
};

std::string renderGif(const TraceRecording& rec, const RenderSettings& settings, const std::string& path)
{
    std::string bytes;
    GifWriter writer(bytes, settings.size, path);
    Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, settings.size, settings.size),
                    cairo_surface_destroy);
    Context cr(cairo_create(surface.get()), cairo_destroy);
    const std::size_t stride = static_cast<std::size_t>(std::max(1, settings.gifFrameStride));
    // Twice real time: a frame per `stride` steps of controlPeriod seconds, shown for half as long.
    const int delay =
        std::max(2, static_cast<int>(std::lround(50.0 * static_cast<double>(stride) * rec.world.controlPeriod)));
    for (std::size_t s = 0;; s = std::min(s + stride, rec.steps.size())) {
        drawPicture(cr.get(), rec, settings, s, true);
        check(cairo_status(cr.get()), path);
        const bool last = s == rec.steps.size();
        writer.addFrame(surface.get(), last ? 200 : delay);  // hold the final frame for 2 s
        if (last) break;
    }
    writer.close();
    return bytes;
}

}  // namespace

void renderTrial(const TraceRecording& recording, const RenderSettings& settings, RenderFormat format,
                 const std::string& path)
{
    std::string bytes;
    switch (format) {
    case RenderFormat::Png: bytes = renderPng(recording, settings, path); break;
    case RenderFormat::Svg: bytes = renderSvg(recording, settings, path); break;
    case RenderFormat::Gif: bytes = renderGif(recording, settings, path); break;
    }
    storage::writeFileAtomic(path, bytes, storage::PathOrigin::UserNamed);  // --render FILE: the user's path
}

}  // namespace replay
