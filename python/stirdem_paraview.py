#!/usr/bin/env pvpython
"""Opens a stirdem run's frames in ParaView: the beads as spheres of their radius coloured by
speed, the chamber and the stirrer as surfaces at each frame's stirrer angle, the time the
simulated one.

    pvpython python/stirdem_paraview.py RUN_DIR [--screenshot FILE.png]

or, in ParaView's Python shell, `exec(open("python/stirdem_paraview.py").read())` after setting
`sys.argv = ["", "RUN_DIR"]`.
"""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, Glyph,
                             Interact, PVDReader, Render, SaveScreenshot, Show)

args = sys.argv[1:]
run = args[0] if args else "."
screenshot = args[args.index("--screenshot") + 1] if "--screenshot" in args else None
frames = os.path.join(run, "frames")
if not os.path.exists(os.path.join(frames, "beads.pvd")):
    sys.exit(f"{run}: no frames (run with output.frame_interval_s set)")

beads = PVDReader(registrationName="beads", FileName=os.path.join(frames, "beads.pvd"))
surfaces = PVDReader(registrationName="surfaces", FileName=os.path.join(frames, "surfaces.pvd"))
view = GetActiveViewOrCreate("RenderView")

# The glyph's sphere has a radius of 0.5: scaled by twice the bead's radius, it is the bead.
spheres = Glyph(registrationName="spheres", Input=beads, GlyphType="Sphere")
spheres.ScaleArray = ["POINTS", "radius_m"]
spheres.ScaleFactor = 2.0
spheres.GlyphMode = "All Points"
spheres.GlyphType.ThetaResolution = 16
spheres.GlyphType.PhiResolution = 12
shown = Show(spheres, view)
ColorBy(shown, ("POINTS", "speed_m_s"))
shown.RescaleTransferFunctionToDataRange(True, False)
shown.SetScalarBarVisibility(view, True)

# The stirrer (moving) solid, the chamber a faint glass.
walls = Show(surfaces, view)
ColorBy(walls, ("CELLS", "moving"))
walls.Opacity = 0.25

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = beads.TimestepValues[-1] if beads.TimestepValues else 0.0
# From the side and a little above, the whole chamber in view.
x0, x1, y0, y1, z0, z1 = surfaces.GetDataInformation().GetBounds()
centre = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]
size = max(x1 - x0, y1 - y0, z1 - z0)
view.CameraFocalPoint = centre
view.CameraPosition = [centre[0], centre[1] - 2.2 * size, centre[2] + 1.1 * size]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
Render()
if screenshot:
    SaveScreenshot(screenshot, view, ImageResolution=[1280, 960])
else:
    Interact()
