// The report page's interactive trajectory viewer: one motion played on a <canvas> with play,
// pause, a slider over its samples, a speed and a readout of the time and every robot's sigma; the
// reference motion as a dashed ghost at the same time. Self-contained: the motion is embedded in
// the page as JSON (<script type="application/json">) and drawn by a script of the page's own,
// shared by every viewer of the page; nothing is fetched, so the page works from file://.
#ifndef LADDER_REPORTS_VIEWER_H_
#define LADDER_REPORTS_VIEWER_H_

#include <cstddef>
#include <string>

#include "trajectory_render.h"

namespace ladder::reports {

/// A viewer embeds at most this many samples of a motion (and of its overlay): a longer one is
/// kept every k-th sample, and its last, so that a page stays small.
inline constexpr size_t kMaxViewerSamples = 4000;

/// The viewer of `view` as an HTML fragment: a <div class="ladder-viewer" id="`id`"> with the
/// canvas, the controls, a legend and the motion's data. `id` is letters, digits, '-' and '_'.
/// The page needs ViewerScript() once, anywhere (it starts the viewers once the page is parsed).
/// @throws std::invalid_argument for what RenderTrajectory refuses, or a bad id.
std::string ViewerHtml(const TrajectoryView& view, const std::string& id);

/// The <script> element every viewer of a page shares (it adds the viewers' style to the page's
/// head). The script exposes each
/// viewer as window.ladderViewers[id] (its sample index, time, speed, whether it plays, the
/// pixels its robots and ghost were drawn at) and mirrors its state on the viewer's element as
/// data-frame, data-time and data-playing.
std::string ViewerScript();

/// A report figure's viewer: ViewerHtml folded in a <details> element ("Play the motion"),
/// after ViewerScript() if `with_script` (the page's first viewer).
std::string ViewerFigure(const TrajectoryView& view, const std::string& id, bool with_script);

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_VIEWER_H_
