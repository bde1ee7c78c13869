// The trajectory pictures: the scene fits the image at equal scale, robots are drawn at start and
// goal in their colours, the ladder snapshots get darker with time, frames show the state at
// their time.
#include "trajectory_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ladder::reports {
namespace {

// A ladder of length 100 carried 300 to the right while turning from 90 to 45 degrees.
TrajectoryView Turning() {
  TrajectoryView v;
  v.title = "test motion";
  v.notes = {"N = 300 steps"};
  v.motion.robots.resize(2);
  v.motion.sigma.resize(2);
  for (int i = 0; i <= 300; ++i) {
    const double t = i, angle = M_PI / 2 - M_PI / 4 * i / 300.0;
    const Vec2 b(i, 0);
    v.motion.t.push_back(t);
    v.motion.robots[1].push_back(b);
    v.motion.robots[0].emplace_back(b + Vec2(100 * std::cos(angle), 100 * std::sin(angle)));
    v.motion.sigma[0].push_back(1.0);
    v.motion.sigma[1].push_back(2.0);
  }
  v.goals = {v.motion.robots[0].back(), v.motion.robots[1].back()};
  v.robot_radii = {10, 10};
  return v;
}

int CountColor(const cv::Mat& image, Color c, int tolerance = 40) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - c.r) + std::abs(p[1] - c.g) + std::abs(p[0] - c.b) <= tolerance) ++n;
    }
  }
  return n;
}

TEST(TrajectoryRender, SizeAndBothRobotsInTheirColours) {
  const Canvas c = RenderTrajectory(Turning(), ImageSize{6.0, 4.0, 100.0});
  EXPECT_EQ(c.image().cols, 600);
  EXPECT_EQ(c.image().rows, 400);
  EXPECT_GT(CountColor(c.image(), RobotColor(0)), 200);
  EXPECT_GT(CountColor(c.image(), RobotColor(1)), 200);
  EXPECT_NE(RobotColor(0), RobotColor(1));
}

TEST(TrajectoryRender, LadderSnapshotsGetDarkerWithTime) {
  TrajectoryView v = Turning();
  v.snapshots = 2;  // the first and the last position only
  const Canvas c = RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0});
  // Strictly grey pixels (r = g = b, neither white nor black) are the ladder snapshots: the
  // first lies in the left third of the image, the last in the right third. Only the middle
  // band of rows is read: the title, the notes and the legend (anti-aliased, so also grey) are
  // above and below it.
  int early = 0, late = 0;
  long early_sum = 0, late_sum = 0;
  for (int y = c.image().rows * 3 / 10; y < c.image().rows * 8 / 10; ++y) {
    for (int x = 0; x < c.image().cols; ++x) {
      const cv::Vec3b p = c.image().at<cv::Vec3b>(y, x);
      if (p[0] != p[1] || p[1] != p[2] || p[0] == 255 || p[0] < 20) continue;
      if (x < c.image().cols / 3) {
        ++early, early_sum += p[0];
      } else if (x > 2 * c.image().cols / 3) {
        ++late, late_sum += p[0];
      }
    }
  }
  ASSERT_GT(early, 10);
  ASSERT_GT(late, 10);
  EXPECT_GT(static_cast<double>(early_sum) / early, static_cast<double>(late_sum) / late + 30)
      << "the first ladder should be lighter than the last";
}

TEST(TrajectoryRender, AnOverlayAddsItsDashedPaths) {
  TrajectoryView v = Turning();
  const Canvas plain = RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0});
  Motion o = v.motion;
  for (std::vector<Vec2>& robot : o.robots) {
    for (Vec2& p : robot) p.y() -= 30;  // a path well apart from the motion's
  }
  o.sigma.clear();
  v.overlay = o;
  const Canvas with = RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0});
  EXPECT_GT(CountColor(with.image(), kAxis, 20), CountColor(plain.image(), kAxis, 20) + 50);
}

TEST(TrajectoryRender, FramesShowTheStateAtTheirTime) {
  const TrajectoryView v = Turning();
  const Canvas first = RenderTrajectoryFrame(v, 0, ImageSize{6.0, 4.0, 100.0});
  const Canvas last = RenderTrajectoryFrame(v, 300, ImageSize{6.0, 4.0, 100.0});
  EXPECT_GT(cv::norm(first.image(), last.image(), cv::NORM_L1), 0.0);
  // Later frames have drawn more of both paths.
  EXPECT_GT(CountColor(last.image(), RobotColor(1)), CountColor(first.image(), RobotColor(1)));
  // An index past the end is the last frame.
  EXPECT_EQ(cv::norm(RenderTrajectoryFrame(v, 10000, ImageSize{6.0, 4.0, 100.0}).image(),
                     last.image(), cv::NORM_INF),
            0.0);
}

// Non-white pixels in the `ring` outer columns of `image`, left and right.
int InkAtSides(const cv::Mat& image, int ring) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (x >= ring && x < image.cols - ring) continue;
      if (image.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255)) ++n;
    }
  }
  return n;
}

// A controller plugin's name may be 40 characters long: the note naming it (with its parameters,
// the instance and N) is wrapped and kept inside the image, the title too; nothing runs off it.
TEST(TrajectoryRender, ALongSubtitleStaysInsideTheImage) {
  const std::string plugin(40, 'w');  // 'w' is the widest lower-case letter
  for (const ImageSize& size : {ImageSize{6.0, 4.0, 100.0}, ImageSize{8.0, 5.0, 150.0}}) {
    TrajectoryView v = Turning();
    v.title = "Fig. 99: " + plugin + ", s = 3, c = 0.5, L = 1600, alpha = 1";
    v.notes = {plugin + " s = 3 c = 0.5 gain = 0.75, L = 1600, alpha = 1 deg: N = 123456 steps " +
                   "(optimal 1602.35)",
               std::string(200, 'W')};  // one word wider than any image: cut short
    const Canvas c = RenderTrajectory(v, size);
    EXPECT_EQ(InkAtSides(c.image(), 4), 0) << size.dpi << " dpi";
    // The header is drawn: ink in the top band.
    int header = 0;
    for (int y = 0; y < c.image().rows / 6; ++y) {
      for (int x = 0; x < c.image().cols; ++x) {
        header += c.image().at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255);
      }
    }
    EXPECT_GT(header, 500);
    const Canvas frame = RenderTrajectoryFrame(v, 100, size);
    EXPECT_EQ(InkAtSides(frame.image(), 4), 0) << size.dpi << " dpi, frame";
  }
}

// The legend under a motion (paths, the overlay's label, start and goal) stays inside a narrow
// image too, with the overlay's long label of a Theorem 1 motion.
TEST(TrajectoryRender, TheLegendFitsANarrowImage) {
  TrajectoryView v = Turning();
  v.overlay = v.motion;
  v.overlay_label = "one optimal motion of many";
  for (const ImageSize& size : {ImageSize{4.0, 3.0, 100.0}, ImageSize{5.0, 4.0, 150.0}}) {
    EXPECT_EQ(InkAtSides(RenderTrajectory(v, size).image(), 4), 0) << size.width_in << " in";
    EXPECT_EQ(InkAtSides(RenderTrajectoryFrame(v, 10, size).image(), 4), 0) << size.width_in;
  }
}

// A regular pentagon of radius 50 carried 300 to the right while turning by 60 degrees.
TrajectoryView Pentagon() {
  TrajectoryView v;
  v.title = "pentagon";
  const size_t n = 5;
  v.motion.robots.resize(n);
  v.motion.sigma.resize(n);
  for (int k = 0; k <= 300; ++k) {
    v.motion.t.push_back(k);
    const double turn = M_PI / 3 * k / 300.0;
    for (size_t i = 0; i < n; ++i) {
      const double a = 2 * M_PI * static_cast<double>(i) / n + turn;
      v.motion.robots[i].emplace_back(k + 50 * std::cos(a), 50 * std::sin(a));
      v.motion.sigma[i].push_back(0.5 * static_cast<double>(i));
    }
  }
  for (size_t i = 0; i < n; ++i) v.goals.push_back(v.motion.robots[i].back());
  v.robot_radii.assign(n, 8.0);
  return v;
}

TEST(TrajectoryRender, EveryRobotOfManyInItsOwnColour) {
  const TrajectoryView v = Pentagon();
  const Canvas c = RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0});
  for (size_t i = 0; i < 5; ++i) EXPECT_GT(CountColor(c.image(), RobotColor(i), 20), 100) << i;
  const Canvas frame = RenderTrajectoryFrame(v, 150, ImageSize{6.0, 4.0, 100.0});
  for (size_t i = 0; i < 5; ++i) EXPECT_GT(CountColor(frame.image(), RobotColor(i), 20), 50) << i;
  // Colours stay apart beyond the palette's seven.
  for (size_t i = 0; i < 16; ++i) {
    for (size_t j = i + 1; j < 16; ++j) EXPECT_NE(RobotColor(i), RobotColor(j)) << i << " " << j;
  }
  // A paper's pair keeps the paper's colours.
  EXPECT_EQ(RobotColor(0), PaletteColor(0));
  EXPECT_EQ(RobotColor(1), PaletteColor(1));
}

TEST(TrajectoryRender, ObstaclesAndBoundsAreDrawnAndFitTheView) {
  TrajectoryView v = Pentagon();
  const Canvas plain = RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0});
  const int before = CountColor(plain.image(), kObstacleColor, 6);  // a few blended edge pixels
  v.obstacles = {{Vec2(100, 100), Vec2(200, 100), Vec2(200, 160), Vec2(100, 160)}};
  v.bounds = std::make_pair(Vec2(-100, -150), Vec2(450, 250));
  const Canvas with = RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0});
  // The obstacle is 100 x 60 of the bounds' 550 x 400, which fill the height of the area.
  const int fill = CountColor(with.image(), kObstacleColor, 6);
  EXPECT_GT(fill, before + 1000);
  EXPECT_GT(CountColor(with.image(), kObstacleEdgeColor, 30),
            CountColor(plain.image(), kObstacleEdgeColor, 30) + 500);
  // An obstacle far away is still in the picture: the view grows to hold it.
  v.bounds.reset();
  v.obstacles = {{Vec2(1000, 1000), Vec2(1100, 1000), Vec2(1100, 1100)}};
  EXPECT_GT(CountColor(RenderTrajectory(v, ImageSize{6.0, 4.0, 100.0}).image(), kObstacleColor, 6),
            before + 50);
}

TEST(TrajectoryRender, ACollisionIsMarkedAtTheLastStateOnly) {
  TrajectoryView v = Pentagon();
  const ImageSize size{6.0, 4.0, 100.0};
  EXPECT_EQ(CountColor(RenderTrajectory(v, size).image(), kCollisionColor, 30), 0);
  v.collision_part = 2;  // robot 2
  // The legend's "collision" marker is in every picture of the run; the mark on the robot only
  // where it met the obstacle.
  const int legend = CountColor(RenderTrajectoryFrame(v, 299, size).image(), kCollisionColor, 30);
  EXPECT_GT(legend, 0);
  EXPECT_GT(CountColor(RenderTrajectory(v, size).image(), kCollisionColor, 30), legend + 50);
  EXPECT_GT(CountColor(RenderTrajectoryFrame(v, 300, size).image(), kCollisionColor, 30),
            legend + 50);
  v.collision_part = 5;  // the payload
  EXPECT_GT(CountColor(RenderTrajectory(v, size).image(), kCollisionColor, 30), legend + 100);
}

TEST(TrajectoryRender, BadMotionsAreRefused) {
  TrajectoryView v;
  EXPECT_THROW(RenderTrajectory(v, ImageSize{}), std::invalid_argument);
  v = Turning();
  v.motion.robots[0].pop_back();
  EXPECT_THROW(RenderTrajectory(v, ImageSize{}), std::invalid_argument);
  v = Turning();
  v.goals.pop_back();
  EXPECT_THROW(RenderTrajectory(v, ImageSize{}), std::invalid_argument);
  v = Turning();
  v.motion.robots.pop_back();
  v.motion.sigma.pop_back();
  v.goals.pop_back();
  v.robot_radii.pop_back();
  EXPECT_THROW(RenderTrajectory(v, ImageSize{}), std::invalid_argument);
}

}  // namespace
}  // namespace ladder::reports
