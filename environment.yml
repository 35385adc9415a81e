# Conda environment for cmaplib, kept equal to requirements.txt (tests/test_setup.py checks it).
# conda env create -f environment.yml && conda activate cmaplib && pip install -e .
name: cmaplib
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy>=2.0,<3
  - scipy>=1.11,<2
  - matplotlib>=3.8,<4
  - pandas>=2.2,<3
  - shapely>=2.0,<3
  - numba>=0.60,<1
  - pyyaml>=6.0,<7
  - rosbags>=0.11.9,<1
  - pillow>=10.0,<13
  - joblib>=1.3,<2
  - tqdm>=4.66,<5
  - jupyterlab>=4.0,<5
  - ipykernel>=6.29,<8
  - ipywidgets>=8.1,<9
  - papermill>=2.6,<3
  - nbconvert>=7.16,<8
  - sphinx>=9.0,<10
  - myst-nb>=1.4,<2
  - sphinx-book-theme>=1.4,<2
  - plotly>=7.1,<8
  - dask>=2024.1,<2027
  - distributed>=2024.1,<2027
  - pytest>=8.0,<10
  - hypothesis>=6.100,<7
  - ruff>=0.16,<1
