"""rotormj.analysis"""
