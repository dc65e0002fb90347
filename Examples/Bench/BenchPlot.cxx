#include "BenchPlot.h"

#include "vtkHeadlessRenderWindowFactory.h"

#include "vtkAxis.h"
#include "vtkChartXY.h"
#include "vtkContextScene.h"
#include "vtkContextView.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPlot.h"
#include "vtkPlotPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTable.h"
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <array>
#include <limits>
#include <map>

namespace lamina_bench
{
std::vector<const Point*> Front(std::vector<const Point*> points)
{
  std::sort(points.begin(), points.end(),
    [](const Point* a, const Point* b) { return a->MedianWall < b->MedianWall; });
  std::vector<const Point*> front;
  double best = std::numeric_limits<double>::max();
  for (const Point* p : points)
  {
    if (p->RMSE < best)
    {
      front.push_back(p);
      best = p->RMSE;
    }
  }
  return front;
}

bool Plot(const std::vector<Point>& points, const std::string& title, const std::string& path)
{
  vtkNew<vtkContextView> view;
  vtkSmartPointer<vtkRenderWindow> window = vtkHeadlessRenderWindowFactory::CreateRenderWindow();
  if (!window)
  {
    return false;
  }
  window->SetSize(900, 600);
  view->SetRenderWindow(window);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->SetShowLegend(true);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("median frame time (s)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("RMSE against the fp64 reference");
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(true);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  const std::map<std::string, std::array<unsigned char, 3>> colours = {
    { "slice2d", { 0, 114, 178 } }, { "slice3d", { 213, 94, 0 } },
    { "slice2d-pre", { 86, 180, 233 } }, { "slice3d-pre", { 230, 159, 0 } },
    { "gpu-raycast", { 0, 158, 115 } }, { "cpu-raycast", { 120, 120, 120 } }
  };
  for (const auto& entry : colours)
  {
    std::vector<const Point*> mine;
    for (const Point& p : points)
    {
      if (p.S.Mapper == entry.first && p.RMSE > 0.0 && p.MedianWall > 0.0)
      {
        mine.push_back(&p);
      }
    }
    if (mine.empty())
    {
      continue;
    }
    const auto& c = entry.second;
    auto table = [](const std::vector<const Point*>& ps)
    {
      vtkNew<vtkTable> t;
      vtkNew<vtkDoubleArray> x, y;
      x->SetName("time");
      y->SetName("rmse");
      for (const Point* p : ps)
      {
        x->InsertNextValue(p->MedianWall);
        y->InsertNextValue(p->RMSE);
      }
      t->AddColumn(x);
      t->AddColumn(y);
      return vtkSmartPointer<vtkTable>(t);
    };
    auto marks = table(mine);
    vtkPlot* points2 = chart->AddPlot(vtkChart::POINTS);
    points2->SetInputData(marks, 0, 1);
    points2->SetColor(c[0], c[1], c[2], 255);
    points2->SetLabel(entry.first);
    static_cast<vtkPlotPoints*>(points2)->SetMarkerStyle(
      entry.first.rfind("slice", 0) == 0 ? vtkPlotPoints::CIRCLE : vtkPlotPoints::SQUARE);
    static_cast<vtkPlotPoints*>(points2)->SetMarkerSize(9.0);
    const std::vector<const Point*> frontPoints = Front(mine);
    if (frontPoints.size() < 2)
    {
      continue; // a front of one point is its mark
    }
    auto front = table(frontPoints);
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(front, 0, 1);
    line->SetColor(c[0], c[1], c[2], 255);
    line->SetWidth(2.0);
    line->SetLabel(entry.first + " front");
  }
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->Write();
  return writer->GetErrorCode() == 0;
}
}
