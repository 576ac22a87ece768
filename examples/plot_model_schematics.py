"""
The models, drawn from themselves
=================================

The schematic of each car is drawn from the model object (``ridebio.plot_schematic``): every
mass at its position, every element by its role, the contacts that can open (the tyres, the seat
cushions) dashed, the passengers at their seats. A model you compose yourself is drawn the same
way; on the command line, ``ridebio draw --model full-car --out DIR``.
"""
import matplotlib.image as mpimg
import matplotlib.pyplot as plt

import ridebio as rb

for name in ("coupled", "half-car", "full-car"):
    path = rb.plot_schematic(rb.build_model(name), f"schematic_{name}.png")
    fig, ax = plt.subplots(figsize=(9, 6))
    ax.imshow(mpimg.imread(path))
    ax.set_axis_off()
    fig.tight_layout()
plt.show()
