// `sightline bench --vs-povray`: the same scene rendered by Debian's POV-Ray 3.7 at the same
// image size, trace depth and thread count with one ray per pixel (-A: no antialiasing), timed
// by POV-Ray's own "Trace Time" (tracing only: no parsing, no bounding), as bench/pov_compare.sh
// does from the shell. The scene goes through exportPov (`sightline export-pov`).
#pragma once

#include "core/scene/Scene.h"

#include <string>
#include <vector>

namespace sightline {

struct PovRayRun {
    std::vector<double> traceMs; // one per run
    double medianMs = 0;
    std::string command; // the povray command line used (for the record)
};

// The povray executable on PATH, or "" when there is none.
std::string findPovRay();
// "POV-Ray 3.7.0.10..." (the line of `povray --version` that starts so), or "unknown".
std::string povRayVersion(const std::string& executable);

// Exports `scene` at width × height and depth `maxDepth`, renders it `runs` times with
//   povray +Iscene.pov +W<w> +H<h> -A +WT<threads> +MV3.7 -D -F
// in a fresh temporary directory (POV-Ray only reads and writes files in a few directories;
// -F writes no image at all: +O/dev/null would make POV-Ray write /dev/null.png),
// and returns POV-Ray's trace times. Throws std::runtime_error when povray fails or prints no
// trace time.
PovRayRun runPovRay(const std::string& executable, const Scene& scene, int width, int height,
                    int maxDepth, int threads, int runs);

// Reads "Trace Time: ... (S seconds)" from POV-Ray's statistics (its stderr) in ms; < 0 if
// there is no such line.
double parsePovTraceMs(const std::string& statistics);

} // namespace sightline
