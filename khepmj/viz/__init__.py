"""Pictures of what evolved: off-screen videos (render), run and arena figures (plots, pictures),
and the choice of OpenGL back end (gl)."""
