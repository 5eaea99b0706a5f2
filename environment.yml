# Conda environment for nonobtuse (the same packages as pyproject.toml's core and `all` extras).
name: nonobtuse
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - numpy>=1.24
  - shapely>=2.0
  - scipy>=1.10
  - matplotlib>=3.7
  - ipywidgets>=8
  - pyvista>=0.42
  - pillow>=9
  - jupyterlab>=4
  - nbval>=0.10
  - voila>=0.5
  - meshio>=5.3
  - h5py>=3
  - ipykernel>=6
  - nbformat>=5.7
  - nbclient>=0.7
  - playwright>=1.40
  - pytest>=7
  - hypothesis>=6.80
  - ruff>=0.4
  - mypy>=1.8
  - tqdm>=4
  - pip
  - pip:
      - triangle>=20230923
      - -e .
