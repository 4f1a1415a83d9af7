"""GRAFCET diagrams: IEC 60848 drawings as SVG, and Graphviz DOT."""
