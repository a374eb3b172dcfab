#include "trueseams/validate/render.h"

#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <set>
#include <thread>

#include "trueseams/util/atomic_file.h"

// Xlib last: it defines macros (Status, Bool, None) that clash with our names.
#include <X11/Xlib.h>
#undef Status
#undef Bool
#undef None

namespace trueseams::validate {
namespace {

using V3 = std::array<double, 3>;
using RGB = std::array<std::uint8_t, 3>;

// Piece colours (right side): a qualitative palette without red or orange, which mark findings.
const RGB kPalette[] = {{86, 140, 200}, {110, 180, 120}, {170, 130, 200}, {90, 180, 190}, {200, 190, 110},
                        {140, 160, 90}, {200, 140, 180}, {120, 120, 190}, {150, 200, 170}, {170, 170, 170}};
const RGB kRed{230, 25, 25}, kOrange{255, 150, 20}, kDefault{150, 175, 210};

RGB pieceColour(int piece) {
  if (piece < 0) return kDefault;
  return kPalette[static_cast<std::size_t>(piece) % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

RGB wrongSide(const RGB& c) {
  // The wrong side: the same hue, much darker and greyer, so both sides read at a glance.
  RGB o;
  for (int k = 0; k < 3; ++k) o[k] = static_cast<std::uint8_t>(0.35 * c[k] + 0.15 * 110);
  return o;
}

Status writePng(vtkRenderWindow* win, const std::string& path) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (!bytes || bytes->GetNumberOfTuples() == 0)
    return Status::failure(ExitCode::WriteFailed, formatLocated(path, "", "PNG encoding failed"));
  return writeFileAtomic(path, std::string(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                                           static_cast<std::size_t>(bytes->GetNumberOfTuples())));
}

struct Scene {
  vtkNew<vtkPolyData> front, back;
  vtkNew<vtkActor> frontActor, backActor;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkTextActor> caption;
  double bounds[6];
  double diag = 1;
};

void buildScene(const TriangleSoup& mesh, const ValidationResult& res, Scene& s, int w, int h) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    pts->SetPoint(static_cast<vtkIdType>(i), mesh.points[i].data());
  const std::size_t nf = mesh.faces.size();
  vtkNew<vtkIdTypeArray> conn;
  conn->SetNumberOfValues(static_cast<vtkIdType>(3 * nf));
  vtkNew<vtkIdTypeArray> offs;
  offs->SetNumberOfValues(static_cast<vtkIdType>(nf + 1));
  for (std::size_t f = 0; f <= nf; ++f) offs->SetValue(static_cast<vtkIdType>(f), static_cast<vtkIdType>(3 * f));
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) conn->SetValue(static_cast<vtkIdType>(3 * f + k), mesh.faces[f][k]);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offs, conn);
  vtkNew<vtkUnsignedCharArray> cf, cb;
  cf->SetNumberOfComponents(3);
  cb->SetNumberOfComponents(3);
  cf->SetNumberOfTuples(static_cast<vtkIdType>(nf));
  cb->SetNumberOfTuples(static_cast<vtkIdType>(nf));
  for (std::size_t f = 0; f < nf; ++f) {
    RGB c;
    if (!mesh.faceColor.empty()) c = mesh.faceColor[f];
    else if (!mesh.vertexColor.empty()) {
      for (int k = 0; k < 3; ++k) {
        int sum = 0;
        for (int q = 0; q < 3; ++q) sum += mesh.vertexColor[mesh.faces[f][q]][k];
        c[k] = static_cast<std::uint8_t>(sum / 3);
      }
    } else {
      c = pieceColour(mesh.pieceOf(f));
    }
    RGB frontC = c, backC = wrongSide(c);
    const bool flaggedWrong = (!mesh.faceSide.empty() && mesh.faceSide[f] == 1) ||
                              (!mesh.vertexSide.empty() && mesh.vertexSide[mesh.faces[f][0]] == 1);
    if (flaggedWrong && mesh.faceColor.empty() && mesh.vertexColor.empty()) std::swap(frontC, backC);
    if (!res.faceNearContact.empty() && res.faceNearContact[f]) frontC = backC = kOrange;
    if (!res.faceIntersects.empty() && res.faceIntersects[f]) frontC = backC = kRed;
    for (int k = 0; k < 3; ++k) {
      cf->SetComponent(static_cast<vtkIdType>(f), k, frontC[k]);
      cb->SetComponent(static_cast<vtkIdType>(f), k, backC[k]);
    }
  }
  s.front->SetPoints(pts);
  s.front->SetPolys(cells);
  s.front->GetCellData()->SetScalars(cf);
  s.back->SetPoints(pts);
  s.back->SetPolys(cells);
  s.back->GetCellData()->SetScalars(cb);
  vtkNew<vtkPolyDataMapper> mf, mb;
  mf->SetInputData(s.front);
  mb->SetInputData(s.back);
  mf->SetScalarModeToUseCellData();
  mb->SetScalarModeToUseCellData();
  s.frontActor->SetMapper(mf);
  s.backActor->SetMapper(mb);
  s.frontActor->GetProperty()->BackfaceCullingOn();
  s.backActor->GetProperty()->FrontfaceCullingOn();
  for (vtkActor* a : {s.frontActor.GetPointer(), s.backActor.GetPointer()}) {
    a->GetProperty()->SetInterpolationToFlat();
    a->GetProperty()->SetAmbient(0.25);
    a->GetProperty()->SetDiffuse(0.75);
    a->GetProperty()->SetSpecular(0.1);
  }
  s.renderer->AddActor(s.frontActor);
  s.renderer->AddActor(s.backActor);
  s.renderer->SetBackground(1, 1, 1);
  s.renderer->SetBackground2(0.85, 0.88, 0.92);
  s.renderer->GradientBackgroundOn();
  s.renderer->SetTwoSidedLighting(true);
  s.caption->GetTextProperty()->SetFontSize(18);
  s.caption->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  s.caption->SetPosition(10, 10);
  s.renderer->AddActor2D(s.caption);
  s.window->SetOffScreenRendering(1);
  s.window->SetSize(w, h);
  s.window->SetMultiSamples(0);
  s.window->AddRenderer(s.renderer);
  s.front->GetBounds(s.bounds);
  const double dx = s.bounds[1] - s.bounds[0], dy = s.bounds[3] - s.bounds[2], dz = s.bounds[5] - s.bounds[4];
  s.diag = std::max(std::sqrt(dx * dx + dy * dy + dz * dz), 1e-9);
}

void lookFrom(Scene& s, const V3& focal, const V3& dir, const V3& up, double radius, bool fit) {
  vtkCamera* cam = s.renderer->GetActiveCamera();
  cam->SetViewAngle(30);
  const double dist = radius / std::tan(15.0 * M_PI / 180.0);
  cam->SetFocalPoint(focal[0], focal[1], focal[2]);
  cam->SetPosition(focal[0] + dir[0] * dist, focal[1] + dir[1] * dist, focal[2] + dir[2] * dist);
  cam->SetViewUp(up[0], up[1], up[2]);
  if (fit) {
    s.renderer->ResetCamera();
    cam->Zoom(1.15);
  }
  s.renderer->ResetCameraClippingRange();
  if (!fit) {
    // Close-ups: keep everything near the spot visible, hide what lies far in front of it.
    double nearP = std::max(dist - 3 * radius, dist * 1e-3);
    cam->SetClippingRange(nearP, dist + 3 * radius);
  }
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

struct Spot {
  V3 position;
  V3 normal;
  double radius;
  std::string caption;
};

V3 faceNormal(const TriangleSoup& m, std::uint32_t f) {
  const auto& t = m.faces[f];
  const V3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
  V3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  V3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return l > 0 ? V3{n[0] / l, n[1] / l, n[2] / l} : V3{0, 0, 1};
}

double faceSize(const TriangleSoup& m, std::uint32_t f) {
  const auto& t = m.faces[f];
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const V3 &a = m.points[t[k]], &b = m.points[t[(k + 1) % 3]];
    s = std::max(s, std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
  }
  return s;
}

}  // namespace

bool displayAvailable(std::string* reason) {
  const char* d = std::getenv("DISPLAY");
  if (!d || !*d) {
    if (reason) *reason = "no X display: DISPLAY is not set (run under `xvfb-run -a` to render headless)";
    return false;
  }
  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) {
    if (reason) *reason = std::string("no X display: cannot open DISPLAY=") + d + " (run under `xvfb-run -a`)";
    return false;
  }
  XCloseDisplay(dpy);
  return true;
}

namespace {

int onXIOError(Display*) {
  std::fputs("trueseams-validate: the X display went away while rendering; rerun under `xvfb-run -a`, or use --no-render\n",
             stderr);
  std::_Exit(static_cast<int>(ExitCode::Internal));
}

// All windows share one display connection that we opened and checked ourselves, so VTK
// never opens (and never aborts on) a display of its own.
RenderOutcome renderWithDisplay(void* dpy, const TriangleSoup& mesh, const ValidationResult& res,
                                const RenderOptions& opt, const std::string& dir) {
  RenderOutcome out;
  const auto t0 = std::chrono::steady_clock::now();
  if (mesh.faces.empty()) {
    out.status = "skipped";
    out.message = "nothing to draw: the mesh has no faces";
    return out;
  }
  Scene s;
  s.window->SetDisplayId(dpy);
  buildScene(mesh, res, s, opt.width, opt.height);
  // Threads: dark lines; declared punctures green; crossings (thread-fabric and
  // thread-thread findings) red.
  vtkNew<vtkPolyData> threadLines, punctures, crossings;
  vtkNew<vtkActor> threadActor, punctureActor, crossingActor;
  if (opt.threads && !opt.threads->polylines.empty()) {
    const ThreadSet& ts = *opt.threads;
    vtkNew<vtkPoints> tp;
    tp->SetDataTypeToDouble();
    for (const auto& p : ts.points) tp->InsertNextPoint(p.data());
    vtkNew<vtkCellArray> lines;
    for (const auto& pl : ts.polylines) {
      lines->InsertNextCell(static_cast<vtkIdType>(pl.size()));
      for (auto v : pl) lines->InsertCellPoint(v);
    }
    threadLines->SetPoints(tp);
    threadLines->SetLines(lines);
    vtkNew<vtkPolyDataMapper> tm;
    tm->SetInputData(threadLines);
    threadActor->SetMapper(tm);
    threadActor->GetProperty()->SetColor(0.12, 0.12, 0.14);
    threadActor->GetProperty()->SetLineWidth(3);
    threadActor->GetProperty()->RenderLinesAsTubesOn();
    s.renderer->AddActor(threadActor);
    auto pointsActor = [&](vtkPolyData* pd, vtkActor* actor, const std::vector<V3>& where, double r, double g, double b,
                           float size) {
      if (where.empty()) return;
      vtkNew<vtkPoints> pp;
      pp->SetDataTypeToDouble();
      vtkNew<vtkCellArray> verts;
      for (const auto& q : where) {
        const vtkIdType id = pp->InsertNextPoint(q.data());
        verts->InsertNextCell(1, &id);
      }
      pd->SetPoints(pp);
      pd->SetVerts(verts);
      vtkNew<vtkPolyDataMapper> pm;
      pm->SetInputData(pd);
      actor->SetMapper(pm);
      actor->GetProperty()->SetColor(r, g, b);
      actor->GetProperty()->SetPointSize(size);
      actor->GetProperty()->RenderPointsAsSpheresOn();
      s.renderer->AddActor(actor);
    };
    std::vector<V3> punct, cross;
    for (std::size_t v = 0; v < ts.points.size(); ++v)
      if (ts.isPuncture[v]) punct.push_back(ts.points[v]);
    for (const auto& t : res.threadFabric) cross.push_back(t.position);
    for (const auto& t : res.threadThread) cross.push_back(t.position);
    pointsActor(punctures, punctureActor, punct, 0.1, 0.7, 0.2, 9);
    pointsActor(crossings, crossingActor, cross, 0.9, 0.05, 0.05, 14);
  }
  const V3 centre{0.5 * (s.bounds[0] + s.bounds[1]), 0.5 * (s.bounds[2] + s.bounds[3]), 0.5 * (s.bounds[4] + s.bounds[5])};
  std::string summary = std::to_string(res.intersectingPairs) + " intersecting pairs (red), " +
                        std::to_string(res.nearContactPairs) + " near-contacts (orange)";
  auto save = [&](const std::string& file, const std::string& caption, const char* kind) -> bool {
    s.caption->SetInput((caption + "   |   " + summary).c_str());
    s.window->Render();
    Status st = writePng(s.window, dir + "/" + file);
    if (!st.ok()) {
      out.status = "failed";
      out.message = st.message;
      return false;
    }
    out.images.push_back({file, caption, kind});
    return true;
  };
  // Whole mesh from six sides (y up, as garments are usually modelled).
  struct View {
    const char* file;
    const char* caption;
    V3 dir, up;
  };
  const View views[] = {{"view_front.png", "front (+z)", {0, 0, 1}, {0, 1, 0}},
                        {"view_back.png", "back (-z)", {0, 0, -1}, {0, 1, 0}},
                        {"view_left.png", "left (-x)", {-1, 0, 0}, {0, 1, 0}},
                        {"view_right.png", "right (+x)", {1, 0, 0}, {0, 1, 0}},
                        {"view_top.png", "top (+y)", {0, 1, 0}, {0, 0, -1}},
                        {"view_iso.png", "three-quarter view", {0.577, 0.577, 0.577}, {0, 1, 0}}};
  if (opt.views)
    for (const View& v : views) {
      lookFrom(s, centre, v.dir, v.up, 0.5 * s.diag, true);
      if (!save(v.file, v.caption, "view")) return out;
    }
  // Close-ups at the worst spots, spread out: intersections, thread crossings, threads in
  // air, near-contacts, non-manifold edges, flipped neighbours, needles.
  std::vector<Spot> spots;
  auto add = [&](const V3& p, std::uint32_t face, double size, std::string cap) {
    for (const auto& q : spots) {
      const double d = std::sqrt((q.position[0] - p[0]) * (q.position[0] - p[0]) + (q.position[1] - p[1]) * (q.position[1] - p[1]) +
                                 (q.position[2] - p[2]) * (q.position[2] - p[2]));
      if (d < q.radius) return;
    }
    const double r = std::clamp(8 * size, 1e-4 * s.diag, 0.15 * s.diag);
    spots.push_back({p, faceNormal(mesh, face), r, std::move(cap)});
  };
  for (const auto& p : res.intersections)
    add(p.position, p.a, std::max(faceSize(mesh, p.a), faceSize(mesh, p.b)),
        "intersection: faces " + std::to_string(p.a) + ", " + std::to_string(p.b));
  for (const auto& t : res.threadFabric)
    if (t.face >= 0)
      add(t.position, static_cast<std::uint32_t>(t.face), faceSize(mesh, static_cast<std::uint32_t>(t.face)),
          "thread " + std::to_string(t.polyline) + " crosses face " + std::to_string(t.face));
  for (const auto& t : res.threadLoose)
    if (t.face >= 0)
      add(t.position, static_cast<std::uint32_t>(t.face), std::max(faceSize(mesh, static_cast<std::uint32_t>(t.face)), t.distance),
          "thread " + std::to_string(t.polyline) + (t.name.empty() ? "" : " (" + t.name + ")") + " " + num(t.distance) +
              " mm off the fabric");
  for (const auto& p : res.nearContacts)
    add(p.position, p.a, std::max(faceSize(mesh, p.a), 4 * p.distance),
        "near-contact " + num(p.distance) + " mm: faces " + std::to_string(p.a) + ", " + std::to_string(p.b));
  for (const auto& e : res.nonManifold)
    add(e.position, e.faces.front(), faceSize(mesh, e.faces.front()), "non-manifold edge " + std::to_string(e.v0) + "-" + std::to_string(e.v1));
  for (const auto& e : res.flipped)
    add(e.position, e.faces.front(), faceSize(mesh, e.faces.front()), "flipped neighbours at edge " + std::to_string(e.v0) + "-" + std::to_string(e.v1));
  for (const auto& f : res.needles) add(f.position, f.face, faceSize(mesh, f.face), "needle face " + std::to_string(f.face));
  if (spots.size() > opt.closeups) spots.resize(opt.closeups);
  s.frontActor->GetProperty()->EdgeVisibilityOn();
  s.backActor->GetProperty()->EdgeVisibilityOn();
  s.frontActor->GetProperty()->SetEdgeColor(0.2, 0.2, 0.2);
  s.backActor->GetProperty()->SetEdgeColor(0.2, 0.2, 0.2);
  for (std::size_t i = 0; i < opt.closeupsAt.size(); ++i) {
    const CloseUp& c = opt.closeupsAt[i];
    const double l = std::sqrt(c.direction[0] * c.direction[0] + c.direction[1] * c.direction[1] + c.direction[2] * c.direction[2]);
    const V3 dir{c.direction[0] / l, c.direction[1] / l, c.direction[2] / l};
    lookFrom(s, c.position, dir, c.up, c.radius, false);
    if (!save("closeup_at_" + std::to_string(i + 1) + ".png", c.caption, "closeup")) return out;
  }
  for (std::size_t i = 0; i < spots.size(); ++i) {
    const Spot& sp = spots[i];
    // Look along the face normal, tilted a little so folds and stacks show depth.
    V3 dir{sp.normal[0] + 0.35, sp.normal[1] + 0.25, sp.normal[2] + 0.3};
    const double l = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    dir = {dir[0] / l, dir[1] / l, dir[2] / l};
    V3 up = std::abs(dir[1]) < 0.9 ? V3{0, 1, 0} : V3{0, 0, 1};
    lookFrom(s, sp.position, dir, up, sp.radius, false);
    const std::string cap = sp.caption + " at (" + num(sp.position[0]) + ", " + num(sp.position[1]) + ", " + num(sp.position[2]) + ")";
    if (!save("closeup_" + std::to_string(i + 1) + ".png", cap, "closeup")) return out;
  }
  // Cross-sections.
  std::vector<SectionPlane> planes = opt.sections;
  if (planes.empty() && opt.autoSection) {
    if (!res.intersections.empty())
      planes.push_back(sectionAcrossNearestBoundary(mesh, res.intersections.front().position, "at the first intersection"));
    else if (!res.nearContacts.empty())
      planes.push_back(sectionAcrossNearestBoundary(mesh, res.nearContacts.front().position, "at the closest near-contact"));
    else if (opt.threads && !opt.threads->points.empty()) {
      // Across the threads: at the declared puncture nearest the middle of the bounding box.
      double best = 1e300;
      V3 p = centre;
      for (std::size_t k = 0; k < opt.threads->points.size(); ++k) {
        if (!opt.threads->isPuncture[k]) continue;
        const auto& c = opt.threads->points[k];
        const double d = (c[0] - centre[0]) * (c[0] - centre[0]) + (c[1] - centre[1]) * (c[1] - centre[1]) + (c[2] - centre[2]) * (c[2] - centre[2]);
        if (d < best) best = d, p = c;
      }
      planes.push_back(sectionAcrossNearestBoundary(mesh, p, "across the threads"));
    } else {
      // The face centroid nearest the middle of the bounding box.
      double best = 1e300;
      V3 p = centre;
      for (const auto& t : mesh.faces) {
        V3 c{0, 0, 0};
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d) c[d] += mesh.points[t[k]][d] / 3;
        const double d = (c[0] - centre[0]) * (c[0] - centre[0]) + (c[1] - centre[1]) * (c[1] - centre[1]) + (c[2] - centre[2]) * (c[2] - centre[2]);
        if (d < best) best = d, p = c;
      }
      planes.push_back(sectionAcrossNearestBoundary(mesh, p, "near the mesh centre"));
    }
  }
  const double radius = opt.sectionRadius > 0 ? opt.sectionRadius : 40 * opt.thickness;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    CrossSection cs = computeCrossSection(mesh, planes[i], radius);
    if (opt.threads) addThreadCuts(cs, *opt.threads);
    vtkNew<vtkContextView> view;
    view->GetRenderWindow()->SetDisplayId(dpy);
    view->GetRenderWindow()->SetOffScreenRendering(1);
    view->GetRenderWindow()->SetSize(opt.width, opt.height);
    view->GetRenderer()->SetBackground(1, 1, 1);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    const auto& pl = planes[i];
    chart->SetTitle("cross-section " + std::to_string(i + 1) + " " + pl.label + ": plane through (" + num(pl.point[0]) + ", " +
                    num(pl.point[1]) + ", " + num(pl.point[2]) + "), normal (" + num(pl.normal[0]) + ", " +
                    num(pl.normal[1]) + ", " + num(pl.normal[2]) + ")");
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("across the seam u (mm)");
    chart->GetAxis(vtkAxis::LEFT)->SetTitle("height v along the surface normal (mm)");
    std::size_t drawn = 0;
    for (const auto& poly : cs.polylines) {
      if (drawn++ >= 400) break;
      vtkNew<vtkTable> table;
      vtkNew<vtkDoubleArray> u, v;
      u->SetName("u");
      v->SetName("v");
      for (const auto& q : poly.points) u->InsertNextValue(q[0]), v->InsertNextValue(q[1]);
      table->AddColumn(u);
      table->AddColumn(v);
      vtkPlot* line = chart->AddPlot(vtkChart::LINE);
      line->SetInputData(table, 0, 1);
      RGB c = pieceColour(poly.piece < 0 ? 0 : poly.piece);
      line->SetColor(c[0], c[1], c[2], 255);
      line->SetWidth(2.0);
    }
    if (!cs.threadPoints.empty()) {
      // Threads cut by the plane: dark dots, about a thread's size.
      vtkNew<vtkTable> table;
      vtkNew<vtkDoubleArray> u, v;
      u->SetName("thread u");
      v->SetName("thread v");
      for (const auto& q : cs.threadPoints) u->InsertNextValue(q[0]), v->InsertNextValue(q[1]);
      table->AddColumn(u);
      table->AddColumn(v);
      vtkPlot* dots = chart->AddPlot(vtkChart::POINTS);
      dots->SetInputData(table, 0, 1);
      dots->SetColor(30, 30, 36, 255);
      dots->SetWidth(6.0);
    }
    if (cs.polylines.empty()) {
      chart->SetTitle(chart->GetTitle() + std::string(" - the plane cuts no faces here"));
    } else {
      // Fixed ranges with a margin, and at least a few thicknesses of height, so that a
      // single flat layer does not fill the plot from edge to edge.
      double ulo = 1e300, uhi = -1e300, vlo = 1e300, vhi = -1e300;
      for (const auto& poly : cs.polylines)
        for (const auto& q : poly.points)
          ulo = std::min(ulo, q[0]), uhi = std::max(uhi, q[0]), vlo = std::min(vlo, q[1]), vhi = std::max(vhi, q[1]);
      const double vmid = 0.5 * (vlo + vhi);
      const double vhalf = std::max(0.5 * (vhi - vlo) * 1.15, 2.0 * opt.thickness);
      const double upad = 0.05 * std::max(uhi - ulo, 1e-12);
      chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
      chart->GetAxis(vtkAxis::BOTTOM)->SetRange(ulo - upad, uhi + upad);
      chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
      chart->GetAxis(vtkAxis::LEFT)->SetRange(vmid - vhalf, vmid + vhalf);
    }
    view->GetRenderWindow()->Render();
    const std::string file = "section_" + std::to_string(i + 1) + ".png";
    Status st = writePng(view->GetRenderWindow(), dir + "/" + file);
    if (!st.ok()) {
      out.status = "failed";
      out.message = st.message;
      return out;
    }
    out.images.push_back({file,
                          "cross-section " + std::to_string(i + 1) + " " + pl.label + ": " + std::to_string(cs.polylines.size()) +
                              " cut polylines within " + num(radius) + " mm (colour = piece)",
                          "section"});
  }
  out.status = "ok";
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

RenderOutcome renderImages(const TriangleSoup& mesh, const ValidationResult& res, const RenderOptions& opt,
                           const std::string& dir) {
  RenderOutcome out;
  const char* d = std::getenv("DISPLAY");
  if (!d || !*d) {
    out.status = "no_display";
    out.message = "no X display: DISPLAY is not set (run under `xvfb-run -a` to render headless)";
    return out;
  }
  // A freshly started Xvfb (or one shared by parallel jobs) sometimes refuses a
  // connection for a moment: try a few times before giving up.
  Display* dpy = nullptr;
  for (int attempt = 0; attempt < 10 && !dpy; ++attempt) {
    if (attempt) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    dpy = XOpenDisplay(nullptr);
  }
  if (!dpy) {
    out.status = "no_display";
    out.message = std::string("no X display: cannot open DISPLAY=") + d + " (run under `xvfb-run -a`)";
    return out;
  }
  auto previous = XSetIOErrorHandler(onXIOError);
  out = renderWithDisplay(dpy, mesh, res, opt, dir);
  XSetIOErrorHandler(previous);
  XCloseDisplay(dpy);
  return out;
}

std::size_t distinctColoursInPng(const std::string& path) {
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str())) return 0;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  if (!img) return 0;
  vtkDataArray* a = img->GetPointData()->GetScalars();
  if (!a) return 0;
  const int nc = a->GetNumberOfComponents();
  std::set<std::uint32_t> colours;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
    std::uint32_t key = 0;
    for (int k = 0; k < std::min(nc, 3); ++k) key = (key << 8) | static_cast<std::uint32_t>(a->GetComponent(i, k));
    colours.insert(key);
  }
  return colours.size();
}

}  // namespace trueseams::validate
