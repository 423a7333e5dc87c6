// `sightline raster card -o CARD.png` (docs/cli.md): every algorithm of raster/ drawn on one
// labelled test card (raster/TestCard.h), written as an 8-bit RGB PNG through an AtomicFile
// (complete or absent). stdout: {"card": PATH, "panels": N, "width": W, "height": H}.
// Bad input (no -o, a directory that does not exist or cannot be written): one line, exit 2.
#include "cli/RasterArgs.h"
#include "cli/RasterCommand.h"
#include "core/image/AtomicFile.h"
#include "core/scene/SceneError.h"
#include "raster/TestCard.h"

#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sightline {

namespace {

struct CardOptions {
    std::string output;
};

void appendBytes(void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<unsigned char>*>(context);
    const auto* begin = static_cast<const unsigned char*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
}

// The card's colours are display colours already: they go to the PNG as they are (no sRGB
// transfer, unlike core/image/PngWriter's linear framebuffers), so a decoded pixel equals the
// card's.
std::vector<unsigned char> encodePng(const Bitmap& image) {
    std::vector<unsigned char> rgb;
    rgb.reserve(image.values().size() * 3);
    for (const std::uint32_t v : image.values()) {
        rgb.push_back(static_cast<unsigned char>(v >> 24));
        rgb.push_back(static_cast<unsigned char>(v >> 16));
        rgb.push_back(static_cast<unsigned char>(v >> 8));
    }
    std::vector<unsigned char> png;
    if (stbi_write_png_to_func(appendBytes, &png, image.width(), image.height(), 3, rgb.data(),
                               image.width() * 3) == 0) {
        throw std::runtime_error("PNG encoding of the test card failed");
    }
    return png;
}

int runCard(const CardOptions& o) {
    checkOutputPath("-o", o.output);
    const TestCard card = renderTestCard(standardCardPanels());
    const std::vector<unsigned char> png = encodePng(card.image);
    writeFileAtomically(o.output, [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    });
    printRasterJson({{"card", o.output},
                     {"panels", card.panels.size()},
                     {"width", card.image.width()},
                     {"height", card.image.height()}});
    return 0;
}

} // namespace

void addRasterCardCommand(CLI::App& raster, std::function<int()>& run) {
    auto o = std::make_shared<CardOptions>();
    CLI::App* cmd =
        raster.add_subcommand("card", "draw every 2D algorithm on one labelled test card (PNG)");
    cmd->add_option("-o,--output", o->output, "the PNG file to write")->required();
    cmd->callback([o, &run] { run = [o] { return runCard(*o); }; });
}

} // namespace sightline
