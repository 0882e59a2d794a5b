"""Hole localisation from one RGB-D frame (002 sec. 2): a region detector, the Hough-gradient
circle fit (sec. 2.2) and the hole normal from depth (sec. 2.3). numpy for the geometry;
OpenCV (the `pegbt[vision]` extra) for the image operations, imported when first used."""
