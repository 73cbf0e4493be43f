// The figure kinds' names: unique, parseable back, and the file stems the report embeds.
#include <gtest/gtest.h>

#include <set>

#include "analysis/run_fit.hpp"
#include "figures/canvas.hpp"
#include "figures/figure_kind.hpp"

using namespace granular::figures;

TEST(FigureKinds, NamesRoundTripAndAreUnique) {
  std::set<std::string> cli, stems;
  for (FigureKind k : all_figure_kinds()) {
    EXPECT_EQ(parse_figure_kind(cli_name(k)), k);
    EXPECT_EQ(parse_figure_kind(file_stem(k)), k);
    cli.insert(cli_name(k));
    stems.insert(file_stem(k));
  }
  EXPECT_EQ(cli.size(), all_figure_kinds().size());
  EXPECT_EQ(stems.size(), all_figure_kinds().size());
  EXPECT_THROW(parse_figure_kind("histogram"), std::invalid_argument);
}

TEST(FigureKinds, StemsAreTheFilesReportMdEmbeds) {
  const granular::analysis::AnalysisOptions o;
  std::set<std::string> embedded(o.figures.begin(), o.figures.end());
  for (FigureKind k : all_figure_kinds()) EXPECT_TRUE(embedded.count(file_stem(k) + ".png")) << file_stem(k);
  EXPECT_EQ(embedded.size(), all_figure_kinds().size());
}

TEST(FigureKinds, DeviceFollowsTheExtension) {
  EXPECT_EQ(device_for("a/b.png"), "pngcairo");
  EXPECT_EQ(device_for("b.PDF"), "pdfcairo");
  EXPECT_EQ(device_for("c.svg"), "svgcairo");
  EXPECT_THROW(device_for("d.eps"), std::invalid_argument);
  EXPECT_THROW(device_for("noext"), std::invalid_argument);
}
