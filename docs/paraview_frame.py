# Renders one frame of a loess-dem ParaView series: grains as glyphs scaled by radius,
# force chains as tubes scaled by the normal force and coloured by the contact's bond state.
# A 3D frame (spheres: the points span z) is seen from above a corner, its grains fainter.
from paraview.simple import *
import sys
d, k, out = sys.argv[1], sys.argv[2], sys.argv[3]
grains = XMLPolyDataReader(FileName=[f"{d}/grains_{k}.vtp"])
contacts = XMLPolyDataReader(FileName=[f"{d}/contacts_{k}.vtp"])
grains.UpdatePipeline()
bounds = grains.GetDataInformation().GetBounds()
solid = bounds[5] - bounds[4] > 0
view = CreateView('RenderView'); view.ViewSize = [900, 1400]; view.Background = [1, 1, 1]
view.UseColorPaletteForBackground = 0
view.OrientationAxesVisibility = 0
glyph = Glyph(Input=grains, GlyphType='Sphere')
glyph.ScaleArray = ['POINTS', 'radius']; glyph.ScaleFactor = 2.0; glyph.GlyphMode = 'All Points'
glyph.GlyphType.ThetaResolution = 24; glyph.GlyphType.PhiResolution = 12
gd = Show(glyph, view); ColorBy(gd, None); gd.DiffuseColor = [0.82, 0.82, 0.80]; gd.Opacity = 0.15 if solid else 0.6
carrying = Threshold(Input=contacts, Scalars=['CELLS', 'force_n'], LowerThreshold=1e-9, UpperThreshold=1e30)
states = [(0, 'unbonded', [0.15, 0.35, 0.9]), (1, 'bond intact', [0.85, 0.1, 0.1]),
          (2, 'broken in tension', [1.0, 0.6, 0.0]), (3, 'broken in shear', [0.1, 0.65, 0.2])]
for value, name, colour in states:
    one = Threshold(Input=carrying, Scalars=['CELLS', 'bond'], LowerThreshold=value - 0.5, UpperThreshold=value + 0.5)
    lines = CellDatatoPointData(Input=ExtractSurface(Input=one))
    tube = Tube(Input=lines, Scalars=['POINTS', 'force_n'], VaryRadius='By Scalar', Radius=0.00003, RadiusFactor=6.0, NumberofSides=8)
    lift = Transform(Input=tube); lift.Transform.Translate = [0, 0, 0 if solid else 0.01]
    td = Show(lift, view); ColorBy(td, None); td.DiffuseColor = colour; td.AmbientColor = colour
    label = Text(Text=name); ld = Show(label, view)
    ld.WindowLocation = 'Any Location'; ld.Position = [0.02, 0.02 + 0.03 * (3 - value)]; ld.Color = colour; ld.FontSize = 22
view.CameraParallelProjection = 0 if solid else 1
cam = GetActiveCamera(); cam.SetViewUp(0, 1, 0)
if solid:
    cx, cy, cz = [(bounds[2 * a] + bounds[2 * a + 1]) / 2 for a in range(3)]
    cam.SetFocalPoint(cx, cy, cz); cam.SetPosition(cx + 0.12, cy + 0.08, cz + 0.16)
ResetCamera(view)
cam.Zoom(1.2 if solid else 1.35)
Render(view)
SaveScreenshot(out, view, ImageResolution=[640, 996])
