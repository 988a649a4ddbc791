"""Table schemas shared by every layer: column names, poses <-> pose columns, xi <-> transforms,
the motion table. Pure functions on arrays and dataframes; nothing here reads a file."""
