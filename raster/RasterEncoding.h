// Image encodings of the notes (#6, #7): run-length (group) encoding with colour, cell encoding
// with n x n patterns, and raster addressing with the incremental address. Each encodes a Bitmap
// of packed colours and decodes it back exactly; the sizes are counted in the notes' "cells"
// (one stored number each), so that the compression ratio is the notes' comparison, e.g. their
// 7 * 11 = 77 pixel cells against 26 cells of runs.
#pragma once

#include "raster/Raster.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline {

struct EncodingSize {
    std::size_t rawCells = 0;     // one cell per pixel (its colour)
    std::size_t encodedCells = 0; // what the encoding stores
    double ratio() const {
        return encodedCells == 0 ? 0.0 : double(rawCells) / double(encodedCells);
    }
};

// --- run-length (group) encoding, #7 -----------------------------------------------------
// Each row is coded separately as runs (colour, length): the notes' information cell
// "intensity, length", with colour "R, G, B, length" (here one packed RGBA colour). A run
// never crosses a row, so a row can be redrawn alone.
struct ColourRun {
    int y = 0;
    int x = 0; // first pixel of the run (derived; not counted as stored)
    std::uint32_t colour = 0;
    int length = 0;
};
struct RunLengthImage {
    int width = 0;
    int height = 0;
    std::vector<ColourRun> runs; // row by row, left to right
    // Two cells per run: colour and length.
    EncodingSize size() const;
};
RunLengthImage encodeRunLength(const Bitmap& image);
Bitmap decodeRunLength(const RunLengthImage& encoded);

// --- cell encoding, #7 ---------------------------------------------------------------------
// The screen is cut into n x n cells; each distinct cell content is one pattern (the notes'
// segment kept in ROM) and the image stores one pattern identifier per cell. Cells hanging over
// the right or bottom border are padded with colour 0 (cropped again on decoding).
struct CellImage {
    int width = 0;
    int height = 0;
    int n = 0;
    int columns = 0; // cells per row: ceil(width / n)
    int rows = 0;
    std::vector<std::vector<std::uint32_t>> patterns; // each n*n colours, row-major
    std::vector<int> grid;                            // rows x columns pattern identifiers
    // One cell per grid entry plus n*n per pattern.
    EncodingSize size() const;
};
// Throws std::invalid_argument unless 1 <= n <= 64.
CellImage encodeCells(const Bitmap& image, int n);
Bitmap decodeCells(const CellImage& encoded);

// --- raster addressing, #7 -----------------------------------------------------------------
// The frame buffer is a linear list of addresses:
//   Address(x, y) = K1 + K2 y + x,  K1 = base - K2 y_min - x_min,  K2 = x_max - x_min,
// with x_max one past the last column (the notes write x_max - x_min for the row length).
// The incremental forms: Address(x +- 1, y) = Address(x, y) +- 1; Address(x, y +- 1) =
// Address(x, y) +- K2; Address(x +- 1, y +- 1) = Address(x, y) +- K2 +- 1.
class RasterAddressing {
public:
    // Throws std::invalid_argument unless xMax > xMin and yMax > yMin.
    RasterAddressing(int xMin, int yMin, int xMax, int yMax, std::int64_t base);

    std::int64_t k1() const { return m_k1; }
    std::int64_t k2() const { return m_k2; }
    std::int64_t base() const { return m_base; }
    bool contains(int x, int y) const {
        return x >= m_xMin && x < m_xMax && y >= m_yMin && y < m_yMax;
    }
    // The direct formula.
    std::int64_t address(int x, int y) const { return m_k1 + m_k2 * y + x; }
    // The incremental form for a step (dx, dy), each in {-1, 0, 1}.
    std::int64_t step(std::int64_t address, int dx, int dy) const {
        return address + dx + (dy > 0 ? m_k2 : dy < 0 ? -m_k2 : 0);
    }

private:
    int m_xMin, m_yMin, m_xMax, m_yMax;
    std::int64_t m_base, m_k1, m_k2;
};

// Stores `image` into linear memory (index = address - base) walking it in a serpentine
// (left to right, down, right to left, ...), every address after the first found by the
// incremental form only. `stepsUsed` counts the +-1 and +-K2 steps taken.
std::vector<std::uint32_t> storeAddressed(const Bitmap& image, const RasterAddressing& addressing,
                                          std::size_t* stepsUsed = nullptr);
// Reads it back with the direct formula.
Bitmap loadAddressed(const std::vector<std::uint32_t>& memory, int width, int height,
                     const RasterAddressing& addressing);

// The addresses of a pixel path: by the incremental form when a pixel is one of the 8
// neighbours of the previous one, else by the direct formula. `incremental[i]` says which.
struct AddressedPixel {
    int x = 0;
    int y = 0;
    std::int64_t address = 0;
    bool incremental = false;
};
std::vector<AddressedPixel> addressPath(const std::vector<Pixel>& path,
                                        const RasterAddressing& addressing);

} // namespace sightline
